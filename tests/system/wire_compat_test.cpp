// ROS 2 wire conventions and type information, seen from a plain Fast DDS participant that
// links none of harc's generated code: it learns the type of /chatter from discovery alone
// and prints a received sample.
#include "child_process.hpp"

#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicType.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>

namespace harc::test {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace ftypes = eprosima::fastrtps::types;

class Discovery final : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex);
    writers.emplace_back(info.info.topicName().to_string(), info.info.typeName().to_string());
    cv.notify_all();
  }
  void on_type_information_received(
      fdds::DomainParticipant* participant, const eprosima::fastrtps::string_255 topic,
      const eprosima::fastrtps::string_255 type_name,
      const eprosima::fastrtps::types::TypeInformation& type_information) override {
    if (std::string(topic.c_str()) != "rt/chatter") return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (requested) return;
      requested = true;
    }
    // TypeLookup: ask the publisher's participant for the type behind the advertised hash.
    std::function<void(const std::string&, const ftypes::DynamicType_ptr)> on_type =
        [this](const std::string&, const ftypes::DynamicType_ptr dyn_type) {
          std::lock_guard<std::mutex> lock(mutex);
          type = dyn_type;
          cv.notify_all();
        };
    participant->register_remote_type(type_information, type_name.to_string(), on_type);
  }
  bool requested = false;
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::pair<std::string, std::string>> writers;
  ftypes::DynamicType_ptr type;
};

TEST(WireCompat, Ros2NamesAndTypeInformationTravel) {
  const int domain = 200 + getpid() % 30;
  ChildProcess talker({HARC_BINARY, "run", "demo_talker", "-p", "demo_talker.rate_hz:=20",
                       "--domain", std::to_string(domain)});
  Discovery discovery;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq;
  factory->get_default_participant_qos(pq);
  pq.wire_protocol().builtin.typelookup_config.use_client = true;
  auto* participant = factory->create_participant(domain, pq, &discovery, fdds::StatusMask::none());
  ASSERT_NE(participant, nullptr);
  {
    std::unique_lock<std::mutex> lock(discovery.mutex);
    ASSERT_TRUE(discovery.cv.wait_for(lock, std::chrono::seconds(15), [&] {
      return discovery.type != nullptr;
    })) << "no type information for rt/chatter";
    bool chatter = false;
    for (const auto& [topic, type] : discovery.writers) {
      if (topic == "rt/chatter") {
        chatter = true;
        EXPECT_EQ(type, "std_msgs::msg::dds_::String_");
      }
    }
    EXPECT_TRUE(chatter) << "the talker's writer must be on rt/chatter";
  }
  // register_remote_type registered the type with the participant under its wire name.
  ASSERT_FALSE(participant->find_type("std_msgs::msg::dds_::String_").empty());
  auto* topic = participant->create_topic("rt/chatter", "std_msgs::msg::dds_::String_",
                                          fdds::TOPIC_QOS_DEFAULT);
  auto* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  auto* reader = subscriber->create_datareader(topic, rq);
  ASSERT_NE(reader, nullptr);
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (text.empty() && std::chrono::steady_clock::now() < deadline) {
    ftypes::DynamicData_ptr data(
        ftypes::DynamicDataFactory::get_instance()->create_data(discovery.type));
    fdds::SampleInfo info;
    if (reader->take_next_sample(data.get(), &info) == ReturnCode_t::RETCODE_OK &&
        info.valid_data) {
      data->get_string_value(text, data->get_member_id_by_name("data"));
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  EXPECT_EQ(text.rfind("Hello World: ", 0), 0u) << "printed: '" << text << "'";
  participant->delete_contained_entities();
  factory->delete_participant(participant);
}

}  // namespace
}  // namespace harc::test
