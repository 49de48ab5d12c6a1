#pragma once
// Process-wide registry of every type of idl/, for generic tools that do not know a type at
// compile time (topic echo/pub, bag record/play): wire name → TopicDataType factory, IDL text.

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace harc::msg {

struct TypeEntry {
  std::string wire_name;  ///< e.g. "std_msgs::msg::dds_::String_"
  std::string idl_file;   ///< e.g. "common.idl"
  void (*register_type_objects)();
  std::function<std::unique_ptr<eprosima::fastdds::dds::TopicDataType>()> make_type;
};

class TypeRegistry {
 public:
  /// The registry holding every harc type; filled on first use.
  static const TypeRegistry& instance();

  void add(TypeEntry entry);
  void add_idl(const std::string& file, const std::string& text);

  /// nullptr when the type is not one of harc's.
  const TypeEntry* find(const std::string& wire_name) const;
  const std::map<std::string, TypeEntry>& entries() const { return entries_; }
  /// The IDL text of a file, "" when unknown.
  const std::string& idl_text(const std::string& file) const;
  /// The IDL of a type's file with the files it includes, in ROS 2's "ros2idl" schema layout
  /// (dependencies after `=====` separator lines), as MCAP and Foxglove expect.
  std::string ros2idl_schema(const std::string& wire_name) const;
  /// Registers the TypeObjects of every harc IDL file (idempotent).
  void register_all_type_objects() const;

 private:
  std::map<std::string, TypeEntry> entries_;
  std::map<std::string, std::string> idl_;
};

}  // namespace harc::msg
