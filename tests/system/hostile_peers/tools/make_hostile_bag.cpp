// Writes an MCAP bag of std_msgs/String messages, 1 ms apart, with the project's own bag
// writer, then damages it as asked, for the `harc bag play` hostile-input checks:
//   make_hostile_bag OUT clean|jump56|max|badmsg [N]
//   jump56: message 5's log time is pushed by 2^56 ns (2.3 years);
//   max:    the last message's log time is 2^64 - 1;
//   badmsg: message 2 of the (single) chunk names a channel that does not exist, and the
//           chunk CRC is zeroed (0 = unchecked, as MCAP allows), so only that record is bad.
#include <harc/bag/mcap_reader.hpp>
#include <harc/bag/mcap_writer.hpp>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace {

std::vector<uint8_t> cdr_string(const std::string& s) {
  std::vector<uint8_t> b = {0x00, 0x01, 0x00, 0x00};  // CDR_LE encapsulation
  const auto n = static_cast<uint32_t>(s.size() + 1);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(n >> (8 * i)));
  b.insert(b.end(), s.begin(), s.end());
  b.push_back(0);
  return b;
}

uint64_t u64(const std::vector<uint8_t>& b, std::size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | b[at + static_cast<std::size_t>(i)];
  return v;
}

int corrupt_message(std::vector<uint8_t>& b, uint64_t chunk_start, int k) {
  const std::size_t body = chunk_start + 9;
  std::memset(&b[body + 24], 0, 4);  // uncompressed_crc: unchecked
  std::size_t at = body + 32 + 8;    // compression "" (u32 0), records_length, records
  const std::size_t end = at + u64(b, body + 32);
  for (int seen = 0; at < end; at += 9 + u64(b, at + 1)) {
    if (b[at] == 0x05 && seen++ == k) {
      b[at + 9] = 0xe7;  // channel 999
      b[at + 10] = 0x03;
      return 0;
    }
  }
  std::fprintf(stderr, "no message %d in the chunk\n", k);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: make_hostile_bag OUT clean|jump56|max|badmsg [N]\n");
    return 2;
  }
  const std::string out = argv[1], kind = argv[2];
  const int n = argc > 3 ? std::stoi(argv[3]) : 100;
  {
    harc::bag::WriterOptions o;
    o.chunk_size = 1 << 24;  // one chunk
    harc::bag::McapWriter w(out, o);
    const auto schema = w.add_schema("std_msgs/msg/String", "ros2idl", "module std_msgs {};");
    const auto ch = w.add_channel(schema, "/hostile_bag", "cdr",
                                  {{"dds_topic", "rt/hostile_bag"},
                                   {"dds_type", "std_msgs::msg::dds_::String_"},
                                   {"qos", "reliable,volatile"}});
    for (int i = 0; i < n; ++i) {
      uint64_t t = 1'000'000'000ull + static_cast<uint64_t>(i) * 1'000'000ull;
      if (kind == "jump56" && i == 5) t += 1ull << 56;
      if (kind == "max" && i == n - 1) t = std::numeric_limits<uint64_t>::max();
      const auto d = cdr_string("message " + std::to_string(i));
      w.write(ch, t, t, d.data(), d.size(), static_cast<uint32_t>(i));
    }
    w.close();
  }
  if (kind != "badmsg") return 0;
  harc::bag::McapReader r(out);
  const uint64_t chunk = r.summary().chunks.at(0).chunk_start_offset;
  std::ifstream in(out, std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), {});
  in.close();
  if (corrupt_message(b, chunk, 2) != 0) return 1;
  std::ofstream(out, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  return 0;
}
