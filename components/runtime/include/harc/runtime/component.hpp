#pragma once
// The component base. A component is a constructor plus one registration line:
//
//   class Talker final : public harc::Component {
//    public:
//     explicit Talker(harc::ComponentContext& ctx) : Component(ctx) {
//       const double rate = declare_parameter("rate_hz", 10.0, "publish rate", harc::range(0.1,
//       1000)); pub_ = create_publisher<std_msgs::msg::String>("/chatter", harc::qos::reliable());
//       create_timer(harc::from_seconds(1.0 / rate), [this] { pub_.publish(make_message()); });
//     }
//    private:
//     harc::Publisher<std_msgs::msg::String> pub_;
//   };
//   HARC_REGISTER_COMPONENT(Talker, "demo_talker")
//
// Contract:
// - Callbacks of one component (subscriptions, timers, services, QoS events) never run
//   concurrently: DDS listener threads only queue work on the component's executor.
// - Everything created with create_* lives as long as the component; the returned handles
//   may be kept or dropped.
// - The constructor declares parameters and creates endpoints; it must not do external I/O
//   (sockets, devices, threads): `harc run --list` constructs components in listing mode,
//   where endpoints are inert. Start I/O in on_activate(), which the container calls after
//   every component of the process is constructed (never in listing mode).
// - Topic names are absolute ("/walker/odom"); "~/x" resolves to "/<instance name>/x".
// - Every component publishes /harc/health at 1 Hz (wall time) and serves parameter
//   services ~/list_parameters, ~/get_parameters, ~/set_parameters.

#include <harc/msg/message_traits.hpp>
#include <harc/runtime/clock.hpp>
#include <harc/runtime/context.hpp>
#include <harc/runtime/detail/endpoints.hpp>
#include <harc/runtime/executor.hpp>
#include <harc/runtime/logger.hpp>
#include <harc/runtime/parameters.hpp>
#include <harc/runtime/qos.hpp>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace harc {

/// What the container hands a component's constructor.
struct ComponentContext {
  Context& process;
  std::string instance;  ///< unique name in the process (defaults to the registered type name)
  std::string type;      ///< registered type name
  std::map<std::string, ParameterOverride> overrides;
  bool listing_only = false;  ///< constructed only to list its parameters
  /// Constructed for real (parameters checked, files loaded) but every endpoint is inert and
  /// only recorded (declared_endpoints()): `harc security policy`. Never activated.
  bool declare_only = false;
};

template <class Msg>
class Publisher {
 public:
  Publisher() = default;
  explicit Publisher(std::shared_ptr<detail::Writer> writer) : writer_(std::move(writer)) {}
  /// Publishes one sample; false if the DDS write failed (logged and counted) or inert.
  bool publish(const Msg& msg) const { return writer_ && writer_->write(&msg); }
  /// Number of matched subscriptions.
  int matched_count() const { return writer_ ? writer_->matched_count() : 0; }
  explicit operator bool() const { return writer_ != nullptr; }

 private:
  std::shared_ptr<detail::Writer> writer_;
};

class Subscription {
 public:
  Subscription() = default;
  explicit Subscription(std::shared_ptr<detail::Reader> reader) : reader_(std::move(reader)) {}
  int matched_count() const { return reader_ ? reader_->matched_count() : 0; }

 private:
  std::shared_ptr<detail::Reader> reader_;
};

/// A handle to a timer: cancel() stops it (idempotent). Dropping the handle keeps it running.
class Timer {
 public:
  Timer() = default;
  Timer(Executor* executor, int id) : executor_(executor), id_(id) {}
  void cancel() {
    if (executor_ != nullptr) executor_->cancel_timer(id_);
    executor_ = nullptr;
  }

 private:
  Executor* executor_ = nullptr;
  int id_ = -1;
};

class Service {
 public:
  Service() = default;
  explicit Service(std::shared_ptr<detail::ServiceServer> server) : server_(std::move(server)) {}

 private:
  std::shared_ptr<detail::ServiceServer> server_;
};

/// A service client. call() blocks the calling thread up to `timeout`; it may be used from a
/// component callback (replies are matched on the DDS listener thread, not the executor).
template <class Srv>
class Client {
 public:
  using Request = typename Srv::Request;
  using Response = typename Srv::Response;
  Client() = default;
  explicit Client(std::shared_ptr<detail::ServiceClient> impl) : impl_(std::move(impl)) {}

  /// The reply, or nullopt on timeout / no server.
  std::optional<Response> call(const Request& request, Duration timeout) const {
    if (!impl_) return std::nullopt;
    std::optional<Response> out;
    if (!impl_->call(&request, timeout,
                     [&out](const void* reply) { out = *static_cast<const Response*>(reply); })) {
      return std::nullopt;
    }
    return out;
  }
  /// Waits until a server is matched in both directions.
  bool wait_for_service(Duration timeout) const {
    return impl_ && impl_->wait_for_service(timeout);
  }
  bool service_ready() const { return impl_ && impl_->service_ready(); }

 private:
  std::shared_ptr<detail::ServiceClient> impl_;
};

/// A DDS topic a component declared it writes or reads (a service server reads its request
/// and writes its reply topic, a client the other way round): what `harc security policy`
/// grants. Recorded when endpoints are inert (ComponentContext::declare_only, listing_only).
struct DeclaredEndpoint {
  enum class Direction { kPublish, kSubscribe };
  Direction direction;
  std::string dds_topic;  ///< "rt/walker/odom", "rq/can_bridge/enableRequest"
};

enum class LifecycleState : uint8_t { kActive = 1, kDegraded = 2, kError = 3, kFinalizing = 4 };

class Component {
 public:
  explicit Component(ComponentContext& ctx);
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  /// Called once after every component of the process is constructed: start I/O here.
  virtual void on_activate() {}

  const std::string& name() const { return instance_; }
  const std::string& type_name() const { return type_; }
  Executor& executor() { return executor_; }
  ParameterStore& parameters() { return parameters_; }
  const ParameterStore& parameters() const { return parameters_; }
  Logger& log() { return logger_; }
  Time now() const { return process_.clock().now(); }
  const Clock& clock() const { return process_.clock(); }
  Context& process() { return process_; }

  /// Adds n to a counter shown in /harc/health (thread-safe).
  void count(const std::string& counter, int64_t n = 1);
  std::map<std::string, int64_t> counters() const;
  /// Logs an error and shows it as last_error (state degraded) in /harc/health.
  void report_error(const std::string& what);
  /// Throws the ConfigError of a parameter whose value a core refused:
  /// "component 'x': parameter 'name': why" (the process exits 2).
  [[noreturn]] void parameter_error(const std::string& name, const std::string& why) const;
  /// Stops the executor and deletes every DDS endpoint (the container calls it before
  /// destroying the component; idempotent).
  void shutdown();

 protected:
  template <class T>
  T declare_parameter(const std::string& name, const T& default_value,
                      const std::string& description, ParameterOptions options = {});
  std::string declare_parameter(const std::string& name, const char* default_value,
                                const std::string& description, ParameterOptions options = {}) {
    return declare_parameter<std::string>(name, std::string(default_value), description, options);
  }

  template <class Msg>
  Publisher<Msg> create_publisher(const std::string& topic, const Qos& qos);

  /// `callback` is void(const Msg&) or void(const Msg&, const MessageInfo&).
  template <class Msg, class F>
  Subscription create_subscription(const std::string& topic, const Qos& qos, F callback,
                                   SubscriptionOptions options = {});

  /// A periodic timer on the component's clock (simulated time aware).
  Timer create_timer(Duration period, std::function<void()> callback);
  /// A periodic timer on the steady clock, whatever the component's clock.
  Timer create_wall_timer(Duration period, std::function<void()> callback);

  template <class Srv>
  Service create_service(
      const std::string& name,
      std::function<typename Srv::Response(const typename Srv::Request&)> handler);
  template <class Srv>
  Client<Srv> create_client(const std::string& name);
  /// A service client for types known only at run time (bridges, generic tools): the
  /// request and reply TopicDataTypes are the generated ones (msg::TypeRegistry's
  /// make_type), and call() takes and hands out samples of them (their createData()).
  /// nullptr in listing mode.
  std::shared_ptr<detail::ServiceClient> create_generic_client(
      const std::string& name, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> request_type,
      std::unique_ptr<eprosima::fastdds::dds::TopicDataType> reply_type);

  bool listing_only() const { return listing_only_; }

 public:
  /// With inert endpoints (declare_only, listing_only): every topic the constructor declared,
  /// /harc/health and the parameter services included, in declaration order; else empty.
  const std::vector<DeclaredEndpoint>& declared_endpoints() const { return declared_; }

 private:
  void declare_topic(DeclaredEndpoint::Direction direction, const std::string& topic);
  void declare_service(bool server, const std::string& name);
  detail::EndpointEnv env();
  std::string resolve(const std::string& name) const;
  void keep(std::shared_ptr<void> endpoint);
  void publish_health();
  void create_parameter_services();

  Context& process_;
  std::string instance_;
  std::string type_;
  bool listing_only_;
  bool inert_;  ///< endpoints are recorded, not created (listing_only or declare_only)
  Logger logger_;
  Executor executor_;
  SteadyClock wall_clock_;
  ParameterStore parameters_;
  Time started_;
  mutable std::mutex state_mutex_;
  std::map<std::string, int64_t> counters_;
  std::string last_error_;
  Time last_error_stamp_;
  std::vector<std::shared_ptr<void>> endpoints_;
  std::vector<DeclaredEndpoint> declared_;
  std::shared_ptr<detail::Writer> health_writer_;
  std::shared_ptr<detail::Liveness> liveness_ = std::make_shared<detail::Liveness>();
};

// ---- templates ---------------------------------------------------------------------------

template <class T>
T Component::declare_parameter(const std::string& name, const T& default_value,
                               const std::string& description, ParameterOptions options) {
  using Traits = ParameterTraits<T>;
  using Stored = typename Traits::Stored;
  ParameterDescriptor descriptor{name, Traits::kType, description, options};
  if constexpr (std::is_same_v<T, int>) {
    // An int parameter must fit an int whatever the declared range says.
    const double lo = -2147483648.0, hi = 2147483647.0;
    descriptor.options.min = options.min ? std::max(*options.min, lo) : lo;
    descriptor.options.max = options.max ? std::min(*options.max, hi) : hi;
  }
  const ParameterValue value =
      parameters_.declare(descriptor, ParameterValue(Stored(default_value)));
  return static_cast<T>(std::get<Stored>(value));
}

template <class Msg>
Publisher<Msg> Component::create_publisher(const std::string& topic, const Qos& qos) {
  if (inert_) {
    declare_topic(DeclaredEndpoint::Direction::kPublish, topic);
    return Publisher<Msg>();
  }
  MessageTraits<Msg>::register_type_objects();
  auto writer = detail::Writer::create(
      env(), resolve(topic), std::make_unique<typename MessageTraits<Msg>::PubSubType>(), qos);
  keep(writer);
  return Publisher<Msg>(writer);
}

template <class Msg, class F>
Subscription Component::create_subscription(const std::string& topic, const Qos& qos, F callback,
                                            SubscriptionOptions options) {
  if (inert_) {
    declare_topic(DeclaredEndpoint::Direction::kSubscribe, topic);
    return Subscription();
  }
  MessageTraits<Msg>::register_type_objects();
  detail::Reader::Callback erased;
  if constexpr (std::is_invocable_v<F, const Msg&, const MessageInfo&>) {
    erased = [cb = std::move(callback)](const void* s, const MessageInfo& info) {
      cb(*static_cast<const Msg*>(s), info);
    };
  } else {
    static_assert(
        std::is_invocable_v<F, const Msg&>,
        "subscription callback must be void(const Msg&) or void(const Msg&, const MessageInfo&)");
    erased = [cb = std::move(callback)](const void* s, const MessageInfo&) {
      cb(*static_cast<const Msg*>(s));
    };
  }
  auto reader = detail::Reader::create(env(), resolve(topic),
                                       std::make_unique<typename MessageTraits<Msg>::PubSubType>(),
                                       qos, std::move(erased), std::move(options));
  keep(reader);
  return Subscription(reader);
}

template <class Srv>
Service Component::create_service(
    const std::string& name,
    std::function<typename Srv::Response(const typename Srv::Request&)> handler) {
  if (inert_) {
    declare_service(/*server=*/true, name);
    return Service();
  }
  using Req = typename Srv::Request;
  using Rep = typename Srv::Response;
  MessageTraits<Req>::register_type_objects();
  auto server = detail::ServiceServer::create(
      env(), resolve(name), std::make_unique<typename MessageTraits<Req>::PubSubType>(),
      std::make_unique<typename MessageTraits<Rep>::PubSubType>(),
      [h = std::move(handler)](const void* req, void* rep) {
        *static_cast<Rep*>(rep) = h(*static_cast<const Req*>(req));
      });
  keep(server);
  return Service(server);
}

template <class Srv>
Client<Srv> Component::create_client(const std::string& name) {
  if (inert_) {
    declare_service(/*server=*/false, name);
    return Client<Srv>();
  }
  using Req = typename Srv::Request;
  using Rep = typename Srv::Response;
  MessageTraits<Req>::register_type_objects();
  auto client = detail::ServiceClient::create(
      env(), resolve(name), std::make_unique<typename MessageTraits<Req>::PubSubType>(),
      std::make_unique<typename MessageTraits<Rep>::PubSubType>());
  keep(client);
  return Client<Srv>(client);
}

}  // namespace harc

#include <harc/runtime/registry.hpp>
