#pragma once
// MCAP writer: schemas and channels in the data section, messages in chunks (uncompressed,
// or zstd by option)
// (each followed by its Message Index records), and on close() a summary (schemas,
// channels, statistics, chunk indexes, summary offsets) so readers answer `info` from the
// end of the file without scanning. CRCs are written for chunks, the data section and the
// summary. Not thread-safe: one writer thread (the recorder queues to it).
#include <cstdio>
#include <string>
#include <vector>

#include "harc/bag/mcap_format.hpp"

namespace harc::bag {

struct WriterOptions {
  std::string profile = "ros2";  ///< MCAP profile: CDR messages, ros2idl/ros2msg schemas
  std::string library = "harc bag";
  std::size_t chunk_size = 1 << 20;  ///< a chunk is closed once it holds this many bytes
  /// Flush each finished chunk to the OS, so a crash loses at most the open chunk.
  bool flush_chunks = true;
  /// Chunk compression: "" (none, rosbag2's default) or "zstd" (its zstd presets).
  std::string compression;
  int zstd_level = 1;
  /// CRC of each chunk's records; rosbag2 leaves it 0 ("not computed", its noChunkCRC default).
  bool chunk_crc = true;
};

class McapWriter {
 public:
  /// Creates (truncates) `path` and writes magic and header. @throws BagError.
  explicit McapWriter(const std::string& path, WriterOptions options = {});
  ~McapWriter();  ///< close()s; errors there are swallowed (call close() to see them)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// @return the new schema id (1, 2, ...).
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  /// @param schema_id 0 for none, else an id from add_schema(). @throws BagError otherwise.
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// Writes a Metadata record into the data section (counted in the statistics).
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  /// Appends one message. @param log_time, publish_time ns since the epoch.
  /// @throws BagError for an unknown channel or a failed write.
  void write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const void* data,
             std::size_t size, uint32_t sequence = 0);
  /// Closes the open chunk, writes data end, summary, footer and magic. Idempotent.
  void close();

  const Statistics& statistics() const { return stats_; }
  uint64_t bytes_written() const { return offset_; }

 private:
  void put(const std::vector<uint8_t>& bytes, bool data_section = true);
  void flush_chunk();

  std::FILE* file_ = nullptr;
  std::string path_;
  WriterOptions options_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk: its records, start/end times, per-channel (log_time, offset) index.
  std::vector<uint8_t> chunk_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  bool closed_ = false;
};

}  // namespace harc::bag
