#include <harc/base/check.hpp>
#include <harc/runtime/names.hpp>

#include <harc/msg/common.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/msg/walker.hpp>

#include <gtest/gtest.h>

#include <regex>

namespace harc::names {
namespace {

TEST(Names, ResolvesLikeRos2) {
  EXPECT_EQ(resolve("/walker/odom", "arb"), "/walker/odom");
  EXPECT_EQ(resolve("chatter", "talker"), "/chatter");
  EXPECT_EQ(resolve("~/enable", "can_bridge"), "/can_bridge/enable");
  for (const char* bad : {"", "/", "//a", "/a/", "/a b", "/1abc", "/a/-b"}) {
    EXPECT_THROW(resolve(bad, "c"), InvalidArgument) << bad;
  }
}

TEST(Names, LengthIsBoundedSoTheDdsNameFitsFastDds) {
  const std::string longest = "/" + std::string(kMaxNameLength - 1, 'a');
  EXPECT_EQ(resolve(longest, "c"), longest);
  EXPECT_LE(service_request_topic(longest).size(), 255u);  // Fast DDS's string_255
  EXPECT_THROW(resolve(longest + "a", "c"), InvalidArgument);
  EXPECT_THROW(resolve("~/" + std::string(kMaxNameLength, 'a'), "c"), InvalidArgument);
  try {
    resolve(std::string(20'000'000, 'a'), "c");
    ADD_FAILURE() << "a 20 MB name was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_LT(std::string(e.what()).size(), 300u);  // the message does not repeat the name
  }
}

TEST(Names, TopicsAndServicesOnTheWire) {
  EXPECT_EQ(topic_to_dds("/walker/odom"), "rt/walker/odom");
  EXPECT_EQ(topic_from_dds("rt/walker/odom"), std::optional<std::string>("/walker/odom"));
  EXPECT_EQ(topic_from_dds("rq/x/yRequest"), std::nullopt);
  EXPECT_EQ(service_request_topic("/can_bridge/enable"), "rq/can_bridge/enableRequest");
  EXPECT_EQ(service_reply_topic("/can_bridge/enable"), "rr/can_bridge/enableReply");
}

TEST(Names, TypeNamesFollowRos2Mangling) {
  EXPECT_EQ(MessageTraits<sensor_msgs::msg::JointState>::PubSubType().getName(),
            std::string("sensor_msgs::msg::dds_::JointState_"));
  EXPECT_EQ(MessageTraits<std_msgs::msg::String>::PubSubType().getName(),
            std::string("std_msgs::msg::dds_::String_"));
  EXPECT_EQ(type_to_ros("sensor_msgs::msg::dds_::JointState_"), "sensor_msgs/msg/JointState");
  EXPECT_EQ(type_from_ros("sensor_msgs/msg/JointState"), "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(type_from_ros("sensor_msgs/JointState"), "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(type_to_ros("NotRos"), "NotRos");
}

TEST(Names, EveryHarcTypeHasARos2WireNameAndIdl) {
  const std::regex wire(R"(^[a-z_]+::(msg|srv)::dds_::[A-Za-z0-9_]+_$)");
  const auto& registry = harc::msg::TypeRegistry::instance();
  ASSERT_GT(registry.entries().size(), 40u);
  for (const auto& [name, entry] : registry.entries()) {
    EXPECT_TRUE(std::regex_match(name, wire)) << name;
    EXPECT_EQ(entry.make_type()->getName(), name);
    EXPECT_FALSE(registry.idl_text(entry.idl_file).empty()) << entry.idl_file;
  }
  const std::string schema = registry.ros2idl_schema("harc_msgs::msg::dds_::WheelState_");
  EXPECT_NE(schema.find("struct WheelState_"), std::string::npos);
  EXPECT_NE(schema.find("IDL: common.idl"), std::string::npos);
}

}  // namespace
}  // namespace harc::names
