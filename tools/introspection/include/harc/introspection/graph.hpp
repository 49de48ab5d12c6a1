#pragma once
// The DDS graph as a command-line tool sees it: participants, endpoints and their QoS,
// built from discovery callbacks (Fast DDS 2.9's get_discovered_* return UNSUPPORTED, so a
// tool keeps its own cache). DDS-free: the DDS listener (dds_session.hpp) translates
// discovery info into these values. Topic names here are DDS names ("rt/walker/odom").
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace harc::introspection {

/// The request/offered QoS that decide whether a writer and a reader match (DDS 1.4 §2.2.3,
/// the "RxO" policies), as carried in discovery.
struct QosSummary {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal, kTransient, kPersistent };
  enum class Liveliness { kAutomatic, kManualByParticipant, kManualByTopic };
  Reliability reliability = Reliability::kBestEffort;
  Durability durability = Durability::kVolatile;
  Liveliness liveliness = Liveliness::kAutomatic;
  double deadline_s = std::numeric_limits<double>::infinity();
  double liveliness_lease_s = std::numeric_limits<double>::infinity();
  bool exclusive_ownership = false;
  std::vector<std::string> partitions;  ///< empty = the default partition

  /// "reliable, transient_local, deadline 0.02 s, liveliness automatic 0.5 s".
  std::string describe() const;
};

/// Why `writer` and `reader` cannot match, one line per broken policy, naming the policy
/// and both values (e.g. "reliability: writer offers best_effort, reader requests
/// reliable"). Empty when they are compatible.
std::vector<std::string> qos_incompatibilities(const QosSummary& writer, const QosSummary& reader);

struct Participant {
  std::string guid;                     ///< GUID prefix, dotted hex
  std::string name;                     ///< participant name (harc: the process name)
  std::string host;                     ///< harc.host property, else the first unicast address
  std::string process;                  ///< harc.process
  int pid = 0;                          ///< harc.pid (0 unknown)
  std::vector<std::string> components;  ///< harc.components
  bool is_tool = false;                 ///< harc.tool: a `harc` command, hidden from node listings
};

struct Endpoint {
  std::string guid;
  std::string participant_guid;
  bool is_writer = false;
  std::string topic;      ///< DDS topic name
  std::string type_name;  ///< wire type name
  QosSummary qos;
  bool has_type_information = false;  ///< discovery carried its TypeInformation/TypeObject
};

struct TopicSummary {
  std::string topic;               ///< DDS name
  std::vector<std::string> types;  ///< distinct type names (more than one: a mismatch)
  int publishers = 0;
  int subscribers = 0;
  std::vector<std::string> hosts;  ///< distinct hosts with endpoints on it
};

/// A service as its request topic shows it: "rq/<name>Request" (ROS 2's naming).
struct ServiceSummary {
  std::string name;                        ///< "/can_bridge/enable"
  std::vector<std::string> request_types;  ///< wire names ("std_srvs::srv::dds_::Trigger_Request_")
  int servers = 0;                         ///< readers of the request topic
  int clients = 0;                         ///< writers of the request topic
};

struct Incompatibility {
  Endpoint writer;
  Endpoint reader;
  std::vector<std::string> reasons;  ///< qos_incompatibilities(), or a type-name mismatch
};

class Graph {
 public:
  void upsert_participant(Participant p);
  /// Removes the participant and every endpoint it owned.
  void remove_participant(const std::string& guid);
  void upsert_endpoint(Endpoint e);
  void remove_endpoint(const std::string& guid);

  const Participant* participant(const std::string& guid) const;
  const std::map<std::string, Participant>& participants() const { return participants_; }
  /// Topics sorted by name. @param all include non-ROS names (rq/, rr/, ros_discovery_info)
  /// and hidden topics (a name part starting with '_', as ROS 2 hides them).
  std::vector<TopicSummary> topics(bool all = false) const;
  std::vector<Endpoint> endpoints(const std::string& topic) const;
  /// Services sorted by name, from the endpoints of their request topics.
  std::vector<ServiceSummary> services() const;
  /// Every writer/reader pair on `topic` that cannot match, and why. Type names must be
  /// equal too (Fast DDS 2.9 drops a type mismatch silently).
  std::vector<Incompatibility> incompatibilities(const std::string& topic) const;
  /// Host shown for an endpoint: its participant's, "?" when unknown.
  std::string host_of(const Endpoint& e) const;

  /// A harc participant described `type_name` on rt/_harc/type_information.
  void add_described_type(const std::string& type_name) { described_.insert(type_name); }
  /// Whether a tool can learn the type of `e`: from discovery or from a harc description.
  bool type_known(const Endpoint& e) const {
    return e.has_type_information || described_.count(e.type_name) > 0;
  }

 private:
  std::map<std::string, Participant> participants_;
  std::map<std::string, Endpoint> endpoints_;
  std::set<std::string> described_;
};

/// "rt/_harc/type_information" and "rt/a/_b" are hidden; "rt/a_b" is not.
bool is_hidden_topic(const std::string& dds_topic);

/// Up to `n` candidates closest to `wanted` by edit distance (ties by name), for "unknown
/// topic /x; did you mean ...". Candidates further than half the name's length are dropped.
std::vector<std::string> closest_names(const std::string& wanted,
                                       const std::vector<std::string>& candidates,
                                       std::size_t n = 3);

}  // namespace harc::introspection
