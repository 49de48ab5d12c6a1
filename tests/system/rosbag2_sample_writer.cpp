// Writes a bag in the form `ros2 bag record -s mcap` writes (rosbag2_storage_mcap's
// mcap_storage.cpp and rosbag2_cpp's LocalMessageDefinitionSource), for rosbag2_play_test.sh:
// profile "ros2"; one schema per type named pkg/msg/Type, "ros2msg" where the type has a .msg
// (std_msgs/msg/String) and "ros2idl" where only an .idl exists (geometry_msgs/msg/Point here);
// channels with rosbag2's metadata only (offered_qos_profiles, topic_type_hash: no harc keys);
// message sequence 0 and publish time = log time; the "rosbag2" Metadata record at the end;
// chunks without CRC, zstd-compressed as with
// the zstd_fast preset (with "none" as the third argument: uncompressed, the default preset).
//   rosbag2_sample_writer OUT.mcap [zstd|none]
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "harc/bag/mcap_writer.hpp"

namespace {

// Humble's `ros2 bag record` metadata of a default publisher (reliable, volatile, depth 10).
const char* const kQos =
    "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n"
    "    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n"
    "    nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n"
    "    sec: 9223372036\n    nsec: 854775807\n  avoid_ros_namespace_conventions: false";

// std_msgs/msg/String.msg as ROS 2 installs it (comments and all).
const char* const kStringMsg =
    "# This was originally provided as an example message.\n"
    "# It is deprecated as of Foxy\n"
    "# It is recommended to create your own semantically meaningful message.\n"
    "# However if you would like to continue using this please use the equivalent in "
    "example_msgs.\n\n"
    "string data\n";

// geometry_msgs/msg/Point as rosidl_adapter generates it, in rosbag2's ros2idl layout.
const char* const kPointIdl =
    "================================================================================\n"
    "IDL: geometry_msgs/msg/Point\n"
    "// generated from rosidl_adapter/resource/msg.idl.em\n"
    "// with input from geometry_msgs/msg/Point.msg\n"
    "// generated code does not contain a copyright notice\n\n\n"
    "module geometry_msgs {\n  module msg {\n"
    "    @verbatim (language=\"comment\", text=\n"
    "      \"This contains the position of a point in free space\")\n"
    "    struct Point {\n      double x;\n\n      double y;\n\n      double z;\n    };\n  };\n};\n";

void put_u32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s OUT.mcap [zstd|none]\n", argv[0]);
    return 2;
  }
  harc::bag::WriterOptions o;
  o.library = "rosbag2_storage_mcap (harc test imitation)";
  o.chunk_crc = false;
  o.compression = argc == 3 && std::strcmp(argv[2], "none") == 0 ? "" : "zstd";
  harc::bag::McapWriter w(argv[1], o);
  const auto s1 = w.add_schema("std_msgs/msg/String", "ros2msg", kStringMsg);
  const auto s2 = w.add_schema("geometry_msgs/msg/Point", "ros2idl", kPointIdl);
  const auto c1 = w.add_channel(s1, "/chatter", "cdr",
                                {{"offered_qos_profiles", kQos}, {"topic_type_hash", ""}});
  const auto c2 =
      w.add_channel(s2, "/point", "cdr", {{"offered_qos_profiles", kQos}, {"topic_type_hash", ""}});
  const uint64_t t0 = 1'700'000'000'000'000'000ull;
  for (int i = 0; i < 50; ++i) {
    const std::string text = "rosbag2 says " + std::to_string(i);
    std::vector<uint8_t> s = {0, 1, 0, 0};  // CDR_LE encapsulation
    put_u32(s, static_cast<uint32_t>(text.size() + 1));
    s.insert(s.end(), text.begin(), text.end());
    s.push_back(0);
    const uint64_t t = t0 + static_cast<uint64_t>(i) * 20'000'000ull;  // 50 Hz
    w.write(c1, t, t, s.data(), s.size(), 0);
    std::vector<uint8_t> p = {0, 1, 0, 0};
    for (const double v : {0.25 * i, -1.5, 42.0}) {
      uint8_t raw[8];
      std::memcpy(raw, &v, 8);
      p.insert(p.end(), raw, raw + 8);
    }
    w.write(c2, t + 1, t + 1, p.data(), p.size(), 0);
  }
  w.add_metadata("rosbag2", {{"ROS_DISTRO", "humble"}});  // as update_metadata() writes it
  w.close();
  return 0;
}
