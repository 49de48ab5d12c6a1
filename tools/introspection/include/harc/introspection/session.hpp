#pragma once
// A command-line tool's view of a DDS domain: one participant (marked harc.tool so node
// listings skip it) whose listener keeps a Graph of everything discovered, plus raw
// subscriptions and publications on any topic by wire type name. The tool participant is
// made by the runtime's create_participant() (harc/runtime/participant.hpp), as a harc
// process's is: the same transports, $HARC_SHM_SEGMENT_KIB and errors, with the XML profile
// in $HARC_DDS_PROFILE — what `harc launch` hands its children — so it discovers the same
// peers they do. Endpoint QoS is a harc::Qos through the runtime's one mapping
// (harc/runtime/qos_fastdds.hpp).
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <harc/runtime/qos.hpp>

#include "harc/introspection/dds_types.hpp"
#include "harc/introspection/graph.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace harc::introspection {

class TypeLookup;

struct SessionOptions {
  std::optional<int> domain_id;    ///< default: $HARC_DOMAIN_ID, else 0
  std::string profile_file;        ///< default: $HARC_DDS_PROFILE ("" = built-in transports)
  std::string tool_name = "harc";  ///< participant name, e.g. "harc topic echo"
};

/// One received sample (payload incl. encapsulation header) and its timestamps (ns).
struct RawSample {
  RawBytes data;
  int64_t source_ns = 0;     ///< writer's source timestamp
  int64_t reception_ns = 0;  ///< when it arrived here (system clock)
};

/// What an endpoint created with `qos` offers or requests, as discovery reports it (the
/// discovered endpoints' summaries are this plus the policies harc::Qos does not express).
QosSummary summary_of(const Qos& qos);

/// Reader QoS that matches the writers discovered on a topic: keep last `depth`, reliable
/// only if they all are, transient local only if they all are (so latched topics deliver
/// their history).
Qos reader_qos_for(const std::vector<Endpoint>& writers, int depth);

class Session {
 public:
  /// @throws ConfigError (bad domain, profile file, $HARC_SHM_SEGMENT_KIB) or DdsError, as
  /// create_participant().
  explicit Session(SessionOptions options = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int domain_id() const { return domain_id_; }

  /// Lets discovery run for `wait` (or until `done(graph)` holds, checked every 50 ms).
  void settle(std::chrono::milliseconds wait,
              const std::function<bool(const Graph&)>& done = nullptr);
  /// A copy of the graph as discovered so far.
  Graph graph() const;

  class Subscription {
   public:
    virtual ~Subscription() = default;
    /// Samples received and dropped (lost or rejected by DDS) so far.
    virtual uint64_t received() const = 0;
    virtual uint64_t lost() const = 0;
  };
  /// Subscribes to a DDS topic with the given wire type name and QoS (history depth
  /// included); `on_sample` runs on a DDS thread.
  /// @throws harc::DdsError if the reader cannot be created.
  std::unique_ptr<Subscription> subscribe(const std::string& dds_topic,
                                          const std::string& type_name, const Qos& qos,
                                          std::function<void(RawSample&&)> on_sample);

  class Publication {
   public:
    virtual ~Publication() = default;
    /// @return false if DDS refused the sample.
    virtual bool publish(const RawBytes& payload) = 0;
    virtual int matched() const = 0;
  };
  /// @param advertise_type register the linked TypeObject (harc types) so that generic
  /// readers elsewhere can print what this tool publishes.
  std::unique_ptr<Publication> advertise(const std::string& dds_topic, const std::string& type_name,
                                         const Qos& qos);

  /// Resolves a type this binary does not link over TypeLookup, from the TypeInformation a
  /// harc participant described on rt/_harc/type_information or a foreign Fast DDS writer
  /// advertised in discovery (TypeLookup::resolve, type_lookup.hpp). Waits up to `timeout`
  /// for both the TypeInformation and the replies; returns nullptr and sets `why` otherwise.
  eprosima::fastrtps::types::DynamicType_ptr resolve_remote_type(const std::string& type_name,
                                                                 std::chrono::milliseconds timeout,
                                                                 std::string* why);

  /// The ros2idl schema of `type_name` (MCAP, Foxglove): harc's registry for the types this
  /// binary links, else what a remote harc participant described; "" when neither knows it.
  std::string schema_for(const std::string& type_name) const;

  /// A schema as an MCAP Schema record carries it (rosbag2's encodings, type_registry.hpp).
  struct McapSchema {
    std::string encoding;  ///< "ros2msg" or "ros2idl"
    std::string text;
  };
  /// What a bag records for `type_name`, as rosbag2 does: the ros2msg schema of the types
  /// this binary links, else the ros2idl schema a remote harc participant described;
  /// nullopt when neither knows the type.
  std::optional<McapSchema> mcap_schema_for(const std::string& type_name) const;

  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }

 private:
  class Listener;
  friend class Listener;
  class Descriptions;
  friend class Descriptions;
  int domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::unique_ptr<Listener> listener_;
  mutable std::mutex mutex_;
  Graph graph_;
  std::unique_ptr<TypeLookup> lookup_;
  std::map<std::string, std::string> remote_schemas_;  // described ros2idl, by type name
  std::unique_ptr<Descriptions> descriptions_;
};

}  // namespace harc::introspection
