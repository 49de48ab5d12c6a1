#pragma once
// The DDS entities a process shares (internal): the participant, one Publisher, one
// Subscriber, and topics reference-counted by name so that several components of a process
// can use one topic. Every type registered here is described on rt/_harc/type_information
// (type_description.hpp) instead of in discovery.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <harc/runtime/type_description.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace harc::detail {

class DdsNode {
 public:
  explicit DdsNode(eprosima::fastdds::dds::DomainParticipant* participant);
  ~DdsNode();

  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }

  /// The topic `dds_name` of type `type` (registered with the participant on first use).
  /// Throws DdsError if the topic exists with another type.
  eprosima::fastdds::dds::Topic* acquire_topic(
      const std::string& dds_name, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type);
  void release_topic(eprosima::fastdds::dds::Topic* topic);

 private:
  struct TopicEntry {
    eprosima::fastdds::dds::Topic* topic;
    int users;
  };
  std::mutex mutex_;
  eprosima::fastdds::dds::DomainParticipant* participant_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, TopicEntry> topics_;
  std::unique_ptr<TypeDescriptionWriter> descriptions_;
};

}  // namespace harc::detail
