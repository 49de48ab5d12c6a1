#pragma once
// Type-erased DDS endpoints behind the typed handles of component.hpp. Internal: component
// code uses Publisher<Msg>, create_subscription, create_service and Client<Srv>.

#include <harc/base/time.hpp>
#include <harc/runtime/qos.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace harc {

class Executor;
class Logger;
class Context;

struct MessageInfo {
  Time source_timestamp;     ///< when the publisher wrote it (publisher's system clock)
  Time reception_timestamp;  ///< when it arrived (this host's system clock)
};

struct SubscriptionOptions {
  /// The publisher missed the QoS deadline (control QoS): run on the component's executor.
  std::function<void()> on_deadline_missed;
  /// A matched publisher's liveliness changed; `alive` is false when none is alive.
  std::function<void(bool alive)> on_liveliness_changed;
  /// Runs the message callback on the DDS thread that delivered the sample whenever the
  /// component's executor is idle, and queues it to the executor otherwise. The callback
  /// still never runs concurrently with the component's other callbacks. This saves the
  /// thread hand-over (about 15 us across processes, see docs/benchmarks.md) and is meant
  /// for short, non-blocking callbacks on control paths: while it runs, the DDS thread
  /// delivers nothing else in this process.
  bool inline_when_idle = false;
};

namespace detail {

/// Whether the owning component still exists. A handle (Publisher, Subscription, ...) may
/// outlive its component; DDS listener threads then must not touch the component.
struct Liveness {
  std::shared_mutex mutex;
  bool alive = true;
};

/// Everything an endpoint needs from its component. executor, logger and count may only be
/// used while holding guard() (listener threads) or from the component's own executor.
struct EndpointEnv {
  Context& context;
  Executor& executor;
  Logger& logger;
  std::function<void(const std::string&, int64_t)> count;
  std::shared_ptr<Liveness> liveness;
  /// Keeps the component from being shut down while held; does not own the lock (test with
  /// owns_lock()) once the component is gone.
  std::shared_lock<std::shared_mutex> guard() const {
    std::shared_lock<std::shared_mutex> lock(liveness->mutex);
    if (!liveness->alive) lock.unlock();
    return lock;
  }
};

/// Takes ownership of `type` if the type name is new to the participant.
class Writer {
 public:
  static std::shared_ptr<Writer> create(EndpointEnv env, const std::string& dds_topic,
                                        std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
                                        const Qos& qos);
  virtual ~Writer() = default;
  virtual bool write(const void* sample) = 0;
  virtual int matched_count() const = 0;
  virtual const std::string& topic() const = 0;
};

class Reader {
 public:
  using Callback = std::function<void(const void* sample, const MessageInfo& info)>;
  static std::shared_ptr<Reader> create(EndpointEnv env, const std::string& dds_topic,
                                        std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
                                        const Qos& qos, Callback callback,
                                        SubscriptionOptions options);
  virtual ~Reader() = default;
  virtual int matched_count() const = 0;
};

class ServiceServer {
 public:
  /// Fills `response` from `request` (both of the service's generated types).
  using Handler = std::function<void(const void* request, void* response)>;
  static std::shared_ptr<ServiceServer> create(
      EndpointEnv env, const std::string& service,
      std::unique_ptr<eprosima::fastdds::dds::TopicDataType> request_type,
      std::unique_ptr<eprosima::fastdds::dds::TopicDataType> response_type, Handler handler);
  virtual ~ServiceServer() = default;
};

class ServiceClient {
 public:
  static std::shared_ptr<ServiceClient> create(
      EndpointEnv env, const std::string& service,
      std::unique_ptr<eprosima::fastdds::dds::TopicDataType> request_type,
      std::unique_ptr<eprosima::fastdds::dds::TopicDataType> response_type);
  virtual ~ServiceClient() = default;
  /// Sends `request`, waits up to `timeout` for the matching reply and copies it into
  /// `response` with `assign(response, reply)`. False on timeout or when no server is matched.
  virtual bool call(const void* request, Duration timeout,
                    const std::function<void(const void* reply)>& on_reply) = 0;
  virtual bool wait_for_service(Duration timeout) = 0;
  virtual bool service_ready() const = 0;
};

}  // namespace detail
}  // namespace harc
