#include <harc/runtime/context.hpp>
#include <harc/runtime/msg_time.hpp>
#include <harc/runtime/detail/dds_node.hpp>
#include <harc/base/check.hpp>
#include <harc/runtime/names.hpp>

#include <harc/msg/system.hpp>
#include <harc/msg/type_registry.hpp>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace harc {

namespace fdds = eprosima::fastdds::dds;

namespace detail {

DdsNode::DdsNode(fdds::DomainParticipant* participant) : participant_(participant) {
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) throw DdsError("cannot create DDS publisher/subscriber");
}

DdsNode::~DdsNode() {
  // Endpoints are deleted by their owners first; whatever is left goes with the participant.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* DdsNode::acquire_topic(const std::string& dds_name, std::unique_ptr<fdds::TopicDataType> type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string type_name = type->getName();
  auto it = topics_.find(dds_name);
  if (it != topics_.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      throw DdsError("topic '" + dds_name + "' is already used with type " + it->second.topic->get_type_name() +
                     " in this process, not " + type_name);
    }
    ++it->second.users;
    return it->second.topic;
  }
  if (participant_->find_type(type_name).empty()) {
    // Advertise the type's hash (TypeInformation) and answer TypeLookup requests, but do not
    // push whole TypeObjects in discovery: Fast DDS 2.9 receivers that lack a nested member's
    // type crash on them (seen with sequences of structs).
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(true);
    fdds::TypeSupport support(type.release());
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
  }
  fdds::Topic* topic = participant_->create_topic(dds_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic '" + dds_name + "' of type " + type_name);
  topics_[dds_name] = TopicEntry{topic, 1};
  return topic;
}

void DdsNode::release_topic(fdds::Topic* topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = topics_.begin(); it != topics_.end(); ++it) {
    if (it->second.topic != topic) continue;
    if (--it->second.users == 0) {
      participant_->delete_topic(topic);
      topics_.erase(it);
    }
    return;
  }
}

}  // namespace detail

namespace {

std::string hostname() {
  // `harc launch` names the deployment's host (network namespaces on one machine share the
  // kernel's host name).
  if (const char* env = std::getenv("HARC_HOST"); env != nullptr && *env != '\0') return env;
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

std::string program_name() {
  std::ifstream comm("/proc/self/comm");
  std::string name;
  std::getline(comm, name);
  return name.empty() ? "harc" : name;
}

// Feeds the simulated clock from /clock (rosgraph_msgs/Clock), on the listener thread, so
// that time moves even while every executor is busy.
class ClockListener final : public fdds::DataReaderListener {
 public:
  explicit ClockListener(SimClock& clock) : clock_(clock) {}
  void on_data_available(fdds::DataReader* reader) override {
    rosgraph_msgs::msg::Clock msg;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      clock_.set(from_msg(msg.clock()));
    }
  }

 private:
  SimClock& clock_;
};

}  // namespace

int resolve_domain_id(std::optional<int> explicit_id) {
  int id = 0;
  if (explicit_id) {
    id = *explicit_id;
  } else if (const char* env = std::getenv("HARC_DOMAIN_ID"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (*end != '\0') throw ConfigError(std::string("HARC_DOMAIN_ID: expected an integer, got '") + env + "'");
    id = static_cast<int>(v);
  }
  if (id < 0 || id > 232) throw ConfigError("domain id " + std::to_string(id) + " out of range [0, 232]");
  return id;
}

std::optional<size_t> resolve_shm_segment_bytes(std::optional<size_t> explicit_bytes) {
  std::optional<size_t> bytes = explicit_bytes;
  std::string source = "shm_segment_bytes";
  if (!bytes) {
    const char* env = std::getenv("HARC_SHM_SEGMENT_KIB");
    if (env == nullptr || *env == '\0') return std::nullopt;
    char* end = nullptr;
    const long long kib = std::strtoll(env, &end, 10);
    if (*end != '\0' || kib < 0) {
      throw ConfigError(std::string("HARC_SHM_SEGMENT_KIB: expected a size in KiB, got '") + env + "'");
    }
    bytes = static_cast<size_t>(kib) * 1024;
    source = "HARC_SHM_SEGMENT_KIB";
  }
  constexpr size_t kMin = 64u << 10, kMax = size_t{1} << 30;
  if (*bytes < kMin || *bytes > kMax) {
    throw ConfigError(source + ": shared-memory segment of " + std::to_string(*bytes / 1024) +
                      " KiB out of range [64 KiB, 1 GiB]");
  }
  return bytes;
}

namespace {
constexpr size_t kDefaultShmSegmentBytes = 8u << 20;

/// Applies `bytes` to the SHM transports of `pq` (a profile's, or harc's own).
void set_shm_segment(fdds::DomainParticipantQos& pq, size_t bytes) {
  for (auto& t : pq.transport().user_transports) {
    if (auto shm = std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
      shm->segment_size(static_cast<uint32_t>(bytes));
    }
  }
}
}  // namespace

struct SimClockFeed {
  std::unique_ptr<ClockListener> listener;
  fdds::DataReader* reader = nullptr;
  fdds::Topic* topic = nullptr;
};

Context::Context(ContextOptions options)
    : domain_id_(resolve_domain_id(options.domain_id)),
      host_(hostname()),
      process_name_(options.process_name.empty() ? program_name() : options.process_name),
      pid_(static_cast<int>(getpid())) {
  // Every harc TypeObject is bound before the participant exists: Fast DDS 2.9 resolves the
  // type information of discovered endpoints on its own threads from the first announcement.
  harc::msg::TypeRegistry::instance().register_all_type_objects();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq;
  if (!options.profile_file.empty()) {
    if (factory->load_XML_profiles_file(options.profile_file) != ReturnCode_t::RETCODE_OK) {
      throw ConfigError(options.profile_file + ": cannot load Fast DDS XML profiles");
    }
    if (!options.participant_profile.empty() &&
        factory->get_participant_qos_from_profile(options.participant_profile, pq) != ReturnCode_t::RETCODE_OK) {
      throw ConfigError(options.profile_file + ": no participant profile '" + options.participant_profile + "'");
    }
    if (options.participant_profile.empty()) factory->get_default_participant_qos(pq);
  } else {
    factory->get_default_participant_qos(pq);
    pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    pq.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    pq.transport().use_builtin_transports = false;
    set_shm_segment(pq, kDefaultShmSegmentBytes);
  }
  if (const auto bytes = resolve_shm_segment_bytes(options.shm_segment_bytes)) set_shm_segment(pq, *bytes);
  pq.name(process_name_);
  // Generic tools (harc topic echo, bag) resolve types they were not built with over TypeLookup.
  pq.wire_protocol().builtin.typelookup_config.use_server = true;
  // A peer that vanishes without saying goodbye is forgotten after this lease.
  pq.wire_protocol().builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(10, 0);
  pq.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(2, 0);
  std::string components;
  for (const auto& c : options.component_names) components += (components.empty() ? "" : ",") + c;
  auto& props = pq.properties().properties();
  props.emplace_back("harc.host", host_, true);
  props.emplace_back("harc.process", process_name_, true);
  props.emplace_back("harc.pid", std::to_string(pid_), true);
  props.emplace_back("harc.components", components, true);
  const std::string enclave = "enclave=/;";
  pq.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(enclave.begin(), enclave.end()));

  fdds::DomainParticipant* participant = factory->create_participant(domain_id_, pq);
  if (participant == nullptr) throw DdsError("cannot create the DDS participant on domain " + std::to_string(domain_id_));
  dds_ = std::make_unique<detail::DdsNode>(participant);

  switch (options.clock) {
    case ClockType::kSteady: clock_ = std::make_unique<SteadyClock>(); break;
    case ClockType::kSystem: clock_ = std::make_unique<SystemClock>(); break;
    case ClockType::kSimulated: {
      auto sim = std::make_unique<SimClock>();
      sim_clock_ = sim.get();
      clock_ = std::move(sim);
      MessageTraits<rosgraph_msgs::msg::Clock>::register_type_objects();
      auto* feed = new SimClockFeed;
      sim_feed_.reset(feed);
      feed->listener = std::make_unique<ClockListener>(*sim_clock_);
      feed->topic = dds_->acquire_topic(names::topic_to_dds("/clock"),
                                        std::make_unique<MessageTraits<rosgraph_msgs::msg::Clock>::PubSubType>());
      fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
      rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;   // matches ROS 2's ClockQoS
      rq.history().depth = 1;
      feed->reader = dds_->subscriber()->create_datareader(feed->topic, rq, feed->listener.get());
      if (feed->reader == nullptr) throw DdsError("cannot subscribe to /clock");
      break;
    }
  }
}

Context::~Context() {
  if (sim_feed_) {
    sim_feed_->reader->set_listener(nullptr);
    dds_->subscriber()->delete_datareader(sim_feed_->reader);
    dds_->release_topic(sim_feed_->topic);
  }
  dds_.reset();
}

fdds::DomainParticipant* Context::participant() { return dds_->participant(); }

}  // namespace harc
