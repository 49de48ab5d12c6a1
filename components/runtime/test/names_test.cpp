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
  for (const auto& [name, entry] : registry.entries()) {
    EXPECT_EQ(entry.ros_name, type_to_ros(name));
    EXPECT_EQ(registry.find_ros(entry.ros_name), &entry);
    EXPECT_TRUE(registry.ros2msg_schema(name).has_value()) << name;
  }
  EXPECT_EQ(registry.find_ros("std_msgs/Header"),
            registry.find("std_msgs::msg::dds_::Header_"));  // the form .msg fields use
  EXPECT_EQ(registry.find_ros("nope/msg/Nope"), nullptr);
  EXPECT_FALSE(registry.ros2msg_schema("nope::msg::dds_::Nope_"));
  EXPECT_EQ(registry.ros2idl_schema("nope::msg::dds_::Nope_"), "");
}

// rosbag2's "ros2msg" (docs/message_definition_encoding.md, LocalMessageDefinitionSource):
// own text first; each dependency once, depth first in sorted order, after "\n" + 80 '=' +
// "\nMSG: <the name the .msg uses>\n".
TEST(Names, Ros2msgSchemaIsWrittenAsRosbag2WritesIt) {
  const std::string sep = "\n" + std::string(80, '=') + "\n";
  const auto schema =
      harc::msg::TypeRegistry::instance().ros2msg_schema("geometry_msgs::msg::dds_::PoseStamped_");
  ASSERT_TRUE(schema);
  EXPECT_EQ(*schema, "std_msgs/Header header\ngeometry_msgs/Pose pose\n" + sep +
                         "MSG: geometry_msgs/Pose\n"
                         "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n" +
                         sep + "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n" + sep +
                         "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 "
                         "w\n" +
                         sep +
                         "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
                         sep + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n");
  // ROS 2's placeholder member of an empty request is not part of the .msg text.
  const auto trigger =
      harc::msg::TypeRegistry::instance().ros2msg_schema("std_srvs::srv::dds_::Trigger_Request_");
  ASSERT_TRUE(trigger);
  EXPECT_EQ(trigger->find("structure_needs_at_least_one_member"), std::string::npos);
}

// rosbag2's "ros2idl": every definition after 80 '=' + "\nIDL: pkg/msg/Name\n", rosidl's form.
TEST(Names, Ros2idlSchemaHasRosidlFormAndNoHarcWireNames) {
  const std::string schema =
      harc::msg::TypeRegistry::instance().ros2idl_schema("harc_msgs::msg::dds_::WheelState_");
  const std::string sep = std::string(80, '=') + "\n";
  EXPECT_EQ(schema.rfind(sep + "IDL: harc_msgs/msg/WheelState\n", 0), 0u) << schema;
  EXPECT_NE(schema.find("\n" + sep + "IDL: std_msgs/msg/Header\n"), std::string::npos);
  EXPECT_NE(schema.find("\n" + sep + "IDL: builtin_interfaces/msg/Time\n"), std::string::npos);
  EXPECT_NE(schema.find("#include \"std_msgs/msg/Header.idl\""), std::string::npos);
  EXPECT_NE(schema.find("    struct WheelState {"), std::string::npos);
  EXPECT_NE(schema.find("std_msgs::msg::Header header;"), std::string::npos);
  EXPECT_EQ(schema.find("dds_"), std::string::npos);
  EXPECT_EQ(schema.find("#ifndef"), std::string::npos);
}

}  // namespace
}  // namespace harc::names
