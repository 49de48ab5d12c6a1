#include "harc/bag/mcap_writer.hpp"

#include <cerrno>
#include <cstring>

#include "zstd_chunk.hpp"

namespace harc::bag {

McapWriter::McapWriter(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw BagError(path + ": cannot create: " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  std::vector<uint8_t> b(std::begin(kMagic), std::end(kMagic));
  ByteWriter w(&b);
  const auto r = w.begin_record(Op::kHeader);
  w.str(options_.profile);
  w.str(options_.library);
  w.end_record(r);
  put(b);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const BagError&) {
    // Destructors must not throw; callers who care call close() themselves.
  }
  if (file_) std::fclose(file_);
}

void McapWriter::put(const std::vector<uint8_t>& bytes, bool data_section) {
  if (closed_) throw BagError(path_ + ": write after close");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw BagError(path_ + ": write failed: " + std::strerror(errno));
  }
  if (data_section) data_crc_ = crc32(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  std::vector<uint8_t> b;
  ByteWriter w(&b);
  encode_record(w, Op::kSchema, s);
  put(b);  // outside chunks: before every message that uses it, whichever chunk that is in
  schemas_.push_back(std::move(s));
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  return schemas_.back().id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) {
    throw BagError("add_channel(" + topic + "): unknown schema id " + std::to_string(schema_id));
  }
  Channel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  std::vector<uint8_t> b;
  ByteWriter w(&b);
  encode_record(w, Op::kChannel, c);
  put(b);
  channels_.push_back(std::move(c));
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  return channels_.back().id;
}

void McapWriter::add_metadata(const std::string& name,
                              const std::map<std::string, std::string>& metadata) {
  std::vector<uint8_t> b;
  ByteWriter w(&b);
  encode_record(w, Op::kMetadata, Metadata{name, metadata});
  put(b);
  ++stats_.metadata_count;
}

void McapWriter::write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time,
                       const void* data, std::size_t size, uint32_t sequence) {
  if (channel_id >= channels_.size()) {
    throw BagError("write: unknown channel id " + std::to_string(channel_id));
  }
  if (chunk_.empty()) {
    chunk_start_ = log_time;
    chunk_end_ = log_time;
  }
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  ByteWriter w(&chunk_);
  const auto r = w.begin_record(Op::kMessage);
  w.u16(channel_id);
  w.u32(sequence);
  w.u64(log_time);
  w.u64(publish_time);
  w.raw(data, size);
  w.end_record(r);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  if (stats_.message_count == 0 || log_time < stats_.message_start_time) {
    stats_.message_start_time = log_time;
  }
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.message_start_time = chunk_start_;
  ci.message_end_time = chunk_end_;
  ci.chunk_start_offset = offset_;
  ci.uncompressed_size = chunk_.size();
  std::vector<uint8_t> compressed;
  if (options_.compression == "zstd") {
    compressed = internal::zstd_compress(chunk_.data(), chunk_.size(), options_.zstd_level);
  }
  const bool zstd = options_.compression == "zstd";
  const uint8_t* records = zstd ? compressed.data() : chunk_.data();
  const std::size_t records_size = zstd ? compressed.size() : chunk_.size();
  ci.compression = options_.compression;
  ci.compressed_size = records_size;
  std::vector<uint8_t> b;
  b.reserve(records_size + 64);
  ByteWriter w(&b);
  const auto r = w.begin_record(Op::kChunk);
  w.u64(chunk_start_);
  w.u64(chunk_end_);
  w.u64(chunk_.size());
  w.u32(options_.chunk_crc ? crc32(0, chunk_.data(), chunk_.size()) : 0);
  w.str(options_.compression);
  w.u64(records_size);
  w.raw(records, records_size);
  w.end_record(r);
  ci.chunk_length = b.size();
  const uint64_t index_start = offset_ + b.size();
  for (const auto& [channel, entries] : chunk_index_) {
    ci.message_index_offsets[channel] = offset_ + b.size();
    const auto ir = w.begin_record(Op::kMessageIndex);
    w.u16(channel);
    w.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      w.u64(t);
      w.u64(off);
    }
    w.end_record(ir);
  }
  ci.message_index_length = offset_ + b.size() - index_start;
  put(b);
  if (options_.flush_chunks) std::fflush(file_);
  chunk_indexes_.push_back(std::move(ci));
  stats_.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::close() {
  if (closed_ || !file_) return;
  flush_chunk();
  {
    std::vector<uint8_t> b;
    ByteWriter w(&b);
    const auto r = w.begin_record(Op::kDataEnd);
    w.u32(data_crc_);
    w.end_record(r);
    put(b, false);
  }
  // Summary: groups of one opcode each, then one Summary Offset per group.
  const uint64_t summary_start = offset_;
  std::vector<uint8_t> s;
  ByteWriter w(&s);
  struct Group {
    Op op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Op op, auto&& body) {
    const uint64_t start = summary_start + s.size();
    body();
    const uint64_t end = summary_start + s.size();
    if (end > start) groups.push_back({op, start, end - start});
  };
  group(Op::kSchema, [&] {
    for (const auto& x : schemas_) encode_record(w, Op::kSchema, x);
  });
  group(Op::kChannel, [&] {
    for (const auto& x : channels_) encode_record(w, Op::kChannel, x);
  });
  group(Op::kStatistics, [&] { encode_record(w, Op::kStatistics, stats_); });
  group(Op::kChunkIndex, [&] {
    for (const auto& x : chunk_indexes_) encode_record(w, Op::kChunkIndex, x);
  });
  const uint64_t summary_offset_start = summary_start + s.size();
  for (const auto& g : groups) {
    const auto r = w.begin_record(Op::kSummaryOffset);
    w.u8(static_cast<uint8_t>(g.op));
    w.u64(g.start);
    w.u64(g.length);
    w.end_record(r);
  }
  // Footer; its CRC covers the summary through the footer's summary_offset_start field.
  w.u8(static_cast<uint8_t>(Op::kFooter));
  w.u64(20);  // written out (not back-patched): the CRC below covers it
  w.u64(summary_start);
  w.u64(summary_offset_start);
  w.u32(crc32(0, s.data(), s.size()));
  s.insert(s.end(), std::begin(kMagic), std::end(kMagic));
  put(s, false);
  closed_ = true;
  if (std::fflush(file_) != 0) throw BagError(path_ + ": flush failed: " + std::strerror(errno));
}

}  // namespace harc::bag
