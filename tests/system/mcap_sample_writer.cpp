// Writes a small bag with harc's MCAP writer and the expectation file for
// mcap_crosscheck.mjs: the DDS-free half of the cross-check (the recorder's half runs
// `harc bag record` on live topics).
//   mcap_sample_writer OUT.mcap OUT.json
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "harc/bag/mcap_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s OUT.mcap OUT.json\n", argv[0]);
    return 2;
  }
  harc::bag::WriterOptions o;
  o.chunk_size = 16 * 1024;  // several chunks, so the chunk index is exercised
  harc::bag::McapWriter w(argv[1], o);
  const auto s1 =
      w.add_schema("std_msgs/msg/String", "ros2idl",
                   "module std_msgs { module msg { struct _String { string data; }; }; };");
  const auto s2 =
      w.add_schema("harc_msgs/msg/Blob", "ros2idl",
                   "module harc_msgs { module msg { struct Blob { sequence<octet> data; }; }; };");
  const auto c1 = w.add_channel(s1, "/chatter", "cdr");
  const auto c2 = w.add_channel(s2, "/blob", "cdr");
  const auto c3 = w.add_channel(s1, "/late", "cdr");
  // CDR: encapsulation header (CDR_LE) then the fields.
  for (int i = 0; i < 500; ++i) {
    const std::string text = "hello " + std::to_string(i);
    std::vector<uint8_t> cdr = {0, 1, 0, 0};
    const uint32_t n = static_cast<uint32_t>(text.size() + 1);
    for (int b = 0; b < 4; ++b) cdr.push_back(static_cast<uint8_t>(n >> (8 * b)));
    cdr.insert(cdr.end(), text.begin(), text.end());
    cdr.push_back(0);
    const uint64_t t = 1'700'000'000'000'000'000ull + static_cast<uint64_t>(i) * 1'000'000ull;
    w.write(c1, t, t, cdr.data(), cdr.size(), static_cast<uint32_t>(i));
    if (i % 10 == 0) {
      std::vector<uint8_t> blob(4 + 4 + 3000, static_cast<uint8_t>(i));
      blob[0] = 0;
      blob[1] = 1;
      blob[2] = 0;
      blob[3] = 0;
      w.write(c2, t + 1, t, blob.data(), blob.size());
    }
    if (i == 499) w.write(c3, t + 2, t, cdr.data(), cdr.size());
  }
  w.close();
  std::ofstream(argv[2]) << R"({"channels": {
  "/chatter": {"schema": "std_msgs/msg/String", "schema_encoding": "ros2idl", "message_encoding": "cdr", "count": 500, "schema_contains": "struct _String"},
  "/blob": {"schema": "harc_msgs/msg/Blob", "schema_encoding": "ros2idl", "message_encoding": "cdr", "count": 50},
  "/late": {"schema": "std_msgs/msg/String", "schema_encoding": "ros2idl", "message_encoding": "cdr", "count": 1}
}}
)";
  return 0;
}
