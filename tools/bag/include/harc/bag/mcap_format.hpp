#pragma once
// MCAP container format, version 0 (https://mcap.dev/spec): record layouts and the
// little-endian byte helpers shared by the writer and the reader. Written by hand from the
// published specification because Debian 12 packages no MCAP library.
//
// File: magic, Header, data records (Schema, Channel, Chunk + Message Index ..., or bare
// Message), Data End, summary (Schema, Channel, Statistics, Chunk Index groups), Summary
// Offset records, Footer, magic. Record = opcode u8, content length u64, content.
#include <cstdint>
#include <harc/base/error.hpp>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace harc::bag {

/// Unreadable or inconsistent bag files, and I/O failures.
class BagError : public FormatError {
 public:
  using FormatError::FormatError;
};

inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

struct Schema {
  uint16_t id = 0;       ///< 0 is reserved (a channel without schema)
  std::string name;      ///< e.g. "harc_msgs/msg/WheelState"
  std::string encoding;  ///< e.g. "ros2idl"
  std::string data;      ///< the schema text (IDL)
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< "cdr"
  std::map<std::string, std::string> metadata;
};

/// A Metadata record: a named string map (rosbag2 writes "rosbag2" {ROS_DISTRO: ...}).
struct Metadata {
  std::string name;
  std::map<std::string, std::string> metadata;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;  ///< ns, earliest log time (0 when no messages)
  uint64_t message_end_time = 0;    ///< ns, latest log time
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

/// CRC-32 (ISO-HDLC, as zlib) continuing from `crc` (0 to start).
uint32_t crc32(uint32_t crc, const void* data, std::size_t size);

/// Appends little-endian fields in MCAP encodings (string/bytes: u32 length + bytes).
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>* out) : out_(out) {}
  void u8(uint8_t v) { out_->push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void str(const std::string& s);
  void raw(const void* data, std::size_t size);
  void map(const std::map<std::string, std::string>& m);
  /// Begins a record: opcode and a length placeholder; end_record() fills the length in.
  std::size_t begin_record(Op op);
  void end_record(std::size_t start);

 private:
  void le(uint64_t v, int bytes);
  std::vector<uint8_t>* out_;
};

/// Reads fields from a bounded span; every read is checked against the end so a corrupt
/// length never reads past the buffer (throws BagError naming the field).
class ByteReader {
 public:
  ByteReader(const uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  uint8_t u8(const char* field);
  uint16_t u16(const char* field) { return static_cast<uint16_t>(le(2, field)); }
  uint32_t u32(const char* field) { return static_cast<uint32_t>(le(4, field)); }
  uint64_t u64(const char* field) { return le(8, field); }
  std::string str(const char* field);
  std::map<std::string, std::string> string_map(const char* field);
  const uint8_t* take(std::size_t n, const char* field);
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  uint64_t le(int bytes, const char* field);
  const uint8_t* p_;
  const uint8_t* end_;
};

// Record codecs: content only (no opcode/length); decoders throw BagError when malformed.
void encode(ByteWriter& w, const Schema& s);
void encode(ByteWriter& w, const Channel& c);
void encode(ByteWriter& w, const Statistics& s);
void encode(ByteWriter& w, const ChunkIndex& c);
void encode(ByteWriter& w, const Metadata& m);
Schema decode_schema(ByteReader r);
Channel decode_channel(ByteReader r);
Statistics decode_statistics(ByteReader r);
ChunkIndex decode_chunk_index(ByteReader r);

/// A whole record: opcode `op`, content length and encode(w, x) as the content.
template <class Record>
void encode_record(ByteWriter& w, Op op, const Record& x) {
  const auto start = w.begin_record(op);
  encode(w, x);
  w.end_record(start);
}

}  // namespace harc::bag
