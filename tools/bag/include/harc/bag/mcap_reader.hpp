#pragma once
// MCAP reader. summary() answers from the summary section at the end of the file when it
// is intact (fast `info`), and otherwise scans the data section. read_messages() walks the
// data section in file order. Damage is skipped where the framing allows: a bad record
// (e.g. a message naming an unknown channel, or too short) is skipped and reading goes
// on with the next one; a chunk with a bad CRC or inconsistent sizes is skipped whole; a
// truncated file is read up to the last intact record — messages inside a cut-off
// uncompressed chunk included. problem() says what was skipped or where reading stopped.
// Only regular files are opened (a FIFO is refused at once, without blocking).
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "harc/bag/mcap_format.hpp"

namespace harc::bag {

struct MessageView {
  const Channel* channel = nullptr;
  uint32_t sequence = 0;
  uint64_t log_time = 0;      ///< ns
  uint64_t publish_time = 0;  ///< ns
  const uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct BagSummary {
  std::string profile, library;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  Statistics statistics;           ///< from the file's Statistics record, or counted by a scan
  std::vector<ChunkIndex> chunks;  ///< only when read from the summary section
  bool from_summary = false;       ///< true: read from the index at the end (no scan)
  uint64_t file_size = 0;
  /// "" when intact, else the first problem (where, and what was skipped or where reading
  /// stopped), with "(and N more problems)" when there were more.
  std::string problem;
  uint64_t problems = 0;  ///< damaged records and chunks skipped, truncation, ...
};

class McapReader {
 public:
  /// Opens the file and checks the leading magic. @throws BagError if it cannot be read or
  /// is not an MCAP file.
  explicit McapReader(const std::string& path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  /// Schemas, channels and counts (cached after the first call).
  const BagSummary& summary();

  /// Calls `on_message` for every message in file order until it returns false.
  /// @return messages delivered. Channels/schemas seen on the way update summary().
  uint64_t read_messages(const std::function<bool(const MessageView&)>& on_message);

  /// What the last read skipped or why it stopped early ("" when the data was intact).
  const std::string& problem() const { return summary_.problem; }

 private:
  bool read_summary_section();
  uint64_t scan(const std::function<bool(const MessageView&)>* on_message);
  bool read_at(uint64_t offset, void* out, std::size_t size);

  std::string path_;
  std::FILE* file_ = nullptr;
  BagSummary summary_;
  bool have_summary_ = false;
};

}  // namespace harc::bag
