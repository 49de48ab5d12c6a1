#include <harc/base/check.hpp>
#include <harc/base/env.hpp>
#include <harc/base/error.hpp>
#include <harc/runtime/context.hpp>
#include <harc/runtime/detail/dds_node.hpp>
#include <harc/runtime/msg_time.hpp>
#include <harc/runtime/names.hpp>
#include <harc/runtime/participant.hpp>

#include <harc/msg/system.hpp>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <unistd.h>

#include <cstdlib>
#include <fstream>

namespace harc {

namespace fdds = eprosima::fastdds::dds;

namespace detail {

DdsNode::DdsNode(fdds::DomainParticipant* participant) : participant_(participant) {
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr)
    throw DdsError("cannot create DDS publisher/subscriber");
  descriptions_ = std::make_unique<TypeDescriptionWriter>(participant_, publisher_);
}

DdsNode::~DdsNode() {
  descriptions_.reset();
  // Endpoints are deleted by their owners first; whatever is left goes with the participant.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* DdsNode::acquire_topic(const std::string& dds_name,
                                    std::unique_ptr<fdds::TopicDataType> type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string type_name = type->getName();
  auto it = topics_.find(dds_name);
  if (it != topics_.end()) {
    if (it->second.topic->get_type_name() != type_name) {
      throw DdsError("topic '" + dds_name + "' is already used with type " +
                     it->second.topic->get_type_name() + " in this process, not " + type_name);
    }
    ++it->second.users;
    return it->second.topic;
  }
  if (participant_->find_type(type_name).empty()) {
    // Nothing about the type in discovery: Cyclone DDS drops endpoints that carry Fast DDS
    // 2.9's TypeInformation, and 2.9 receivers that lack a nested member's type crash on
    // whole TypeObjects. The type is described on rt/_harc/type_information instead, and
    // the participant still answers TypeLookup requests for the hashes given there.
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    fdds::TypeSupport support(type.release());
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
    descriptions_->describe(type_name);
  }
  fdds::Topic* topic = participant_->create_topic(dds_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr)
    throw DdsError("cannot create topic '" + dds_name + "' of type " + type_name);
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

struct SimClockFeed {
  std::unique_ptr<ClockListener> listener;
  fdds::DataReader* reader = nullptr;
  fdds::Topic* topic = nullptr;
};

std::chrono::microseconds resolve_executor_spin(std::optional<std::chrono::microseconds> spin) {
  constexpr long long kMaxUs = 1000;
  std::string source = "executor_spin";
  if (!spin) {
    const auto us = env_integer("HARC_EXECUTOR_SPIN_US", "microseconds");
    if (!us) return Executor::kDefaultSpinBudget;
    spin = std::chrono::microseconds(*us);
    source = "HARC_EXECUTOR_SPIN_US";
  }
  if (spin->count() < 0 || spin->count() > kMaxUs)
    throw ConfigError(source + ": spin budget of " + std::to_string(spin->count()) +
                      " us out of range [0, " + std::to_string(kMaxUs) + "]");
  return *spin;
}

Context::Context(ContextOptions options)
    : domain_id_(resolve_domain_id(options.domain_id)),
      host_(host_name()),
      process_name_(options.process_name.empty() ? program_name() : options.process_name),
      pid_(static_cast<int>(getpid())),
      executor_spin_(resolve_executor_spin(options.executor_spin)) {
  ParticipantOptions po;
  po.domain_id = domain_id_;
  po.name = process_name_;
  po.profile_file = options.profile_file;
  po.participant_profile = options.participant_profile;
  po.shm_segment_bytes = options.shm_segment_bytes;
  po.security = options.security;
  std::string components;
  for (const auto& c : options.component_names) components += (components.empty() ? "" : ",") + c;
  po.properties = {{"harc.host", host_},
                   {"harc.process", process_name_},
                   {"harc.pid", std::to_string(pid_)},
                   {"harc.components", components}};
  // Generic tools (harc topic echo, bag) resolve types they were not built with over TypeLookup.
  po.type_lookup.server = true;
  fdds::DomainParticipant* participant = create_participant(po);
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
      feed->topic = dds_->acquire_topic(
          names::topic_to_dds("/clock"),
          std::make_unique<MessageTraits<rosgraph_msgs::msg::Clock>::PubSubType>());
      fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
      rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;  // matches ROS 2's ClockQoS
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
