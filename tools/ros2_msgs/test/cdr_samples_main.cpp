// harc_msgs_cdr_samples: prints one JSON line per idl/ type (cdr_sample_emit.hpp).
#include <cstdio>

#include "cdr_sample_emit.hpp"

namespace harc::ros2_msgs {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      out += b;
    } else {
      out += static_cast<char>(c);  // UTF-8 passes through
    }
  }
  return out + "\"";
}

void emit_line(const char* wire_name, const unsigned char* cdr, std::size_t size,
               const char* value_json) {
  const auto& registry = msg::TypeRegistry::instance();
  const msg::TypeEntry* entry = registry.find(wire_name);
  const auto ros2msg = registry.ros2msg_schema(wire_name);
  if (entry == nullptr || !ros2msg) {
    std::fprintf(stderr, "%s is not in the type registry\n", wire_name);
    std::exit(1);
  }
  std::string hex;
  static const char* const digits = "0123456789abcdef";
  for (std::size_t i = 0; i < size; ++i) {
    hex += digits[cdr[i] >> 4];
    hex += digits[cdr[i] & 15];
  }
  std::printf(
      "{\"wire\":%s,\"type\":%s,\"cdr\":\"%s\",\"value\":%s,\"ros2msg\":%s,\"ros2idl\":%s}\n",
      json_string(wire_name).c_str(), json_string(entry->ros_name).c_str(), hex.c_str(), value_json,
      json_string(*ros2msg).c_str(), json_string(registry.ros2idl_schema(wire_name)).c_str());
}

}  // namespace harc::ros2_msgs

int main() {
  harc::ros2_msgs::emit_all_samples();
  return 0;
}
