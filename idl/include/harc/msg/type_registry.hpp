#pragma once
// Process-wide registry of every type of idl/, for generic tools that do not know a type at
// compile time (topic echo/pub, bag record/play, the Foxglove bridge): wire name → TopicDataType
// factory, IDL text, and each type's ROS 2 interface text (idl/ros2_interfaces.py).
//
// Schemas are written as rosbag2 writes them into MCAP (rosbag2 docs/message_definition_
// encoding.md; rosbag2_cpp LocalMessageDefinitionSource::get_full_text):
//  - ros2msg: the type's .msg text first, then each dependency not yet written, depth first in
//    sorted order of the names the .msg uses, each after "\n" + 80 '=' + "\nMSG: pkg/Name\n";
//  - ros2idl: every definition, the type's own first, after 80 '=' + "\nIDL: pkg/msg/Name\n",
//    in the form rosidl_adapter generates (module pkg { module msg { struct Name ...).

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace harc::msg {

struct TypeEntry {
  std::string wire_name;  ///< e.g. "std_msgs::msg::dds_::String_"
  std::string idl_file;   ///< e.g. "common.idl"
  void (*register_type_objects)();
  std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>()> make_type;
  std::string ros_name;                  ///< e.g. "std_msgs/msg/String"
  std::string msg_text;                  ///< the type's own .msg text (no dependencies)
  std::vector<std::string> msg_depends;  ///< types the .msg names, as named: "std_msgs/Header"
  std::string idl_text;                  ///< the type's own rosidl .idl text
  std::vector<std::string> idl_depends;  ///< types the .idl includes: "std_msgs/msg/Header"
};

class TypeRegistry {
 public:
  /// The registry holding every harc type; filled on first use.
  static const TypeRegistry& instance();

  void add(TypeEntry entry);
  void add_idl(const std::string& file, const std::string& text);

  /// nullptr when the type is not one of harc's.
  const TypeEntry* find(const std::string& wire_name) const;
  /// By ROS 2 name, "pkg/msg/Name" or "pkg/Name" (as .msg fields name types); nullptr if unknown.
  const TypeEntry* find_ros(const std::string& ros_name) const;
  const std::map<std::string, TypeEntry>& entries() const { return entries_; }
  /// The IDL text of a file, "" when unknown.
  const std::string& idl_text(const std::string& file) const;
  /// The complete "ros2idl" schema of a type (rosidl's .idl form, see above); "" when the type
  /// is not one of harc's. Parsed by @foxglove/ros2idl-parser (tools/ros2_msgs/test).
  std::string ros2idl_schema(const std::string& wire_name) const;
  /// The complete "ros2msg" schema of a type (.msg text and dependencies, see above) — what
  /// bags carry; nullopt when the type is not one of harc's ("" is a valid empty message).
  std::optional<std::string> ros2msg_schema(const std::string& wire_name) const;
  /// Registers the TypeObjects of every harc IDL file (idempotent).
  void register_all_type_objects() const;

 private:
  std::map<std::string, TypeEntry> entries_;
  std::map<std::string, std::string> idl_;
  std::map<std::string, std::string> by_ros_name_;  // "pkg/msg/Name" and "pkg/Name" -> wire
};

}  // namespace harc::msg
