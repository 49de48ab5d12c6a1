// ROS 2 wire conventions and type descriptions, seen from a plain Fast DDS participant that
// links none of harc's generated code: discovery carries no type information from harc (a
// Cyclone DDS peer would drop the endpoint), so it learns the type of /chatter from
// rt/_harc/type_information and TypeLookup, and prints a received sample.
#include "child_process.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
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
namespace rtps = eprosima::fastrtps::rtps;

// harc_msgs/TypeDescription read from the CDR by hand (idl/system.idl: @key string
// type_name; sequence<uint8> fastdds_type_information; string ros2idl), so the test relies
// on the documented wire layout, not on harc's generated code.
struct Description {
  std::string type_name;
  std::vector<uint8_t> type_information;
  std::string ros2idl;
};

class DescriptionType final : public fdds::TopicDataType {
 public:
  DescriptionType() {
    setName("harc_msgs::msg::dds_::TypeDescription_");
    m_typeSize = 1 << 20;
    m_isGetKeyDefined = true;  // the writer's topic is keyed: a reader must be too to match
  }
  bool serialize(void*, rtps::SerializedPayload_t*) override { return false; }
  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    auto& d = *static_cast<Description*>(data);
    try {
      cdr.read_encapsulation();
      cdr >> d.type_name >> d.type_information >> d.ros2idl;
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return 0u; };
  }
  void* createData() override { return new Description(); }
  void deleteData(void* data) override { delete static_cast<Description*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t* handle, bool) override {
    *handle = rtps::InstanceHandle_t();  // received samples carry the writer's key hash
    return true;
  }
};

class Discovery final : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> lock(mutex);
    writers.emplace_back(info.info.topicName().to_string(), info.info.typeName().to_string());
    // What a Cyclone DDS peer rejects (PID 0x75 TYPE_INFORMATION): a harc endpoint must not
    // send it.
    if (info.info.has_type_information() && info.info.type_information().assigned())
      with_type_information.push_back(info.info.topicName().to_string());
    if (info.info.has_type()) with_type_object.push_back(info.info.topicName().to_string());
    cv.notify_all();
  }
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::pair<std::string, std::string>> writers;
  std::vector<std::string> with_type_information, with_type_object;
  ftypes::DynamicType_ptr type;
};

TEST(WireCompat, Ros2NamesAndTypeDescriptionsTravel) {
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

  // The talker describes std_msgs/String on rt/_harc/type_information (latched).
  fdds::TypeSupport description_type(new DescriptionType());
  ASSERT_EQ(description_type.register_type(participant), ReturnCode_t::RETCODE_OK);
  auto* description_topic = participant->create_topic(
      "rt/_harc/type_information", description_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos dq = fdds::DATAREADER_QOS_DEFAULT;
  dq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  dq.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  dq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  auto* description_reader = subscriber->create_datareader(description_topic, dq);
  ASSERT_NE(description_reader, nullptr);
  Description string_description;
  const auto described_by = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (string_description.type_name.empty() && std::chrono::steady_clock::now() < described_by) {
    Description d;
    fdds::SampleInfo info;
    if (description_reader->take_next_sample(&d, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && d.type_name == "std_msgs::msg::dds_::String_") string_description = d;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ASSERT_EQ(string_description.type_name, "std_msgs::msg::dds_::String_")
      << "no description of std_msgs/String on rt/_harc/type_information";
  EXPECT_NE(string_description.ros2idl.find("string data"), std::string::npos)
      << string_description.ros2idl;

  // TypeLookup: ask the talker's participant for the type behind the described hash.
  ftypes::TypeInformation type_information;
  {
    auto bytes = string_description.type_information;
    ASSERT_FALSE(bytes.empty());
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(bytes.data()), bytes.size());
    eprosima::fastcdr::Cdr cdr(buffer);
    type_information.deserialize(cdr);
  }
  std::function<void(const std::string&, const ftypes::DynamicType_ptr)> on_type =
      [&discovery](const std::string&, const ftypes::DynamicType_ptr dyn_type) {
        std::lock_guard<std::mutex> lock(discovery.mutex);
        discovery.type = dyn_type;
        discovery.cv.notify_all();
      };
  participant->register_remote_type(type_information, string_description.type_name, on_type);
  {
    std::unique_lock<std::mutex> lock(discovery.mutex);
    ASSERT_TRUE(discovery.cv.wait_for(lock, std::chrono::seconds(15), [&] {
      return discovery.type != nullptr;
    })) << "TypeLookup did not resolve the described std_msgs/String";
    bool chatter = false;
    for (const auto& [topic, type] : discovery.writers) {
      if (topic == "rt/chatter") {
        chatter = true;
        EXPECT_EQ(type, "std_msgs::msg::dds_::String_");
      }
    }
    EXPECT_TRUE(chatter) << "the talker's writer must be on rt/chatter";
    EXPECT_TRUE(discovery.with_type_information.empty())
        << "a harc writer sent TypeInformation in discovery, on "
        << discovery.with_type_information.front();
    EXPECT_TRUE(discovery.with_type_object.empty())
        << "a harc writer sent a TypeObject in discovery, on "
        << discovery.with_type_object.front();
  }
  // register_remote_type registered the type with the participant under its wire name.
  ASSERT_FALSE(participant->find_type("std_msgs::msg::dds_::String_").empty());
  auto* topic = participant->create_topic("rt/chatter", "std_msgs::msg::dds_::String_",
                                          fdds::TOPIC_QOS_DEFAULT);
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
