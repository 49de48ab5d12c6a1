#pragma once
// ROS 2 naming on the wire, so that stock ROS 2 tools see harc topics and services:
//   topic "/walker/odom"          -> DDS topic "rt/walker/odom"
//   service "/can_bridge/enable"  -> "rq/can_bridge/enableRequest", "rr/can_bridge/enableReply"
//   type harc_msgs::msg::dds_::WheelState_  (the IDL already uses the ROS 2 wire names)

#include <cstddef>
#include <optional>
#include <string>

namespace harc::names {

/// Longest resolved name: Fast DDS 2.9 keeps topic names in a string_255 (longer ones are
/// cut silently), and the longest DDS form of a name is "rq<name>Request" (9 more).
inline constexpr std::size_t kMaxNameLength = 246;

/// Resolves a user-facing name for a component: "~/x" -> "/<component>/x", "x" -> "/x",
/// "/x" unchanged. Throws InvalidArgument for an invalid name (empty, "//", a trailing "/",
/// characters outside [A-Za-z0-9_/~], a token starting with a digit, longer than
/// kMaxNameLength).
std::string resolve(const std::string& name, const std::string& component);

/// "/walker/odom" -> "rt/walker/odom". @pre name is fully resolved.
std::string topic_to_dds(const std::string& name);
/// "rt/walker/odom" -> "/walker/odom"; nullopt for names that are not ROS 2 topics.
std::optional<std::string> topic_from_dds(const std::string& dds_name);
std::string service_request_topic(const std::string& name);  ///< "rq/<name>Request"
std::string service_reply_topic(const std::string& name);    ///< "rr/<name>Reply"

/// "sensor_msgs::msg::dds_::JointState_" -> "sensor_msgs/msg/JointState" (ROS 2 display form);
/// names not following the convention are returned unchanged.
std::string type_to_ros(const std::string& wire_type);
/// "sensor_msgs/msg/JointState" (or ".../JointState") -> "sensor_msgs::msg::dds_::JointState_";
/// a wire name is returned unchanged.
std::string type_from_ros(const std::string& ros_type);

}  // namespace harc::names
