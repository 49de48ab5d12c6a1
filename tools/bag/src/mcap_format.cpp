#include "harc/bag/mcap_format.hpp"

#include <zlib.h>

#include <cstring>

namespace harc::bag {

uint32_t crc32(uint32_t crc, const void* data, std::size_t size) {
  const auto* p = static_cast<const Bytef*>(data);
  // zlib takes uInt lengths: feed big buffers in slices.
  while (size > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = static_cast<uint32_t>(::crc32(crc, p, n));
    p += n;
    size -= n;
  }
  return crc;
}

void ByteWriter::le(uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out_->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

void ByteWriter::str(const std::string& s) {
  u32(static_cast<uint32_t>(s.size()));
  raw(s.data(), s.size());
}

void ByteWriter::raw(const void* data, std::size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  out_->insert(out_->end(), p, p + size);
}

void ByteWriter::map(const std::map<std::string, std::string>& m) {
  uint32_t bytes = 0;
  for (const auto& [k, v] : m) bytes += static_cast<uint32_t>(8 + k.size() + v.size());
  u32(bytes);
  for (const auto& [k, v] : m) {
    str(k);
    str(v);
  }
}

std::size_t ByteWriter::begin_record(Op op) {
  u8(static_cast<uint8_t>(op));
  const auto at = out_->size();
  u64(0);
  return at;
}

void ByteWriter::end_record(std::size_t start) {
  const uint64_t len = out_->size() - start - 8;
  for (int i = 0; i < 8; ++i) (*out_)[start + i] = static_cast<uint8_t>(len >> (8 * i));
}

const uint8_t* ByteReader::take(std::size_t n, const char* field) {
  if (n > remaining()) {
    throw BagError(std::string("field '") + field + "' needs " + std::to_string(n) +
                   " bytes, record has " + std::to_string(remaining()) + " left");
  }
  const auto* at = p_;
  p_ += n;
  return at;
}

uint64_t ByteReader::le(int bytes, const char* field) {
  const auto* p = take(static_cast<std::size_t>(bytes), field);
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

uint8_t ByteReader::u8(const char* field) { return *take(1, field); }

std::string ByteReader::str(const char* field) {
  const auto n = u32(field);
  const auto* p = take(n, field);
  return std::string(reinterpret_cast<const char*>(p), n);
}

std::map<std::string, std::string> ByteReader::string_map(const char* field) {
  const auto bytes = u32(field);
  ByteReader inner(take(bytes, field), bytes);
  std::map<std::string, std::string> m;
  while (inner.remaining() > 0) {
    auto k = inner.str(field);
    m[k] = inner.str(field);
  }
  return m;
}

void encode(ByteWriter& w, const Schema& s) {
  w.u16(s.id);
  w.str(s.name);
  w.str(s.encoding);
  w.str(s.data);  // bytes: u32 length + data, same layout as a string
}

void encode(ByteWriter& w, const Channel& c) {
  w.u16(c.id);
  w.u16(c.schema_id);
  w.str(c.topic);
  w.str(c.message_encoding);
  w.map(c.metadata);
}

void encode(ByteWriter& w, const Statistics& s) {
  w.u64(s.message_count);
  w.u16(s.schema_count);
  w.u32(s.channel_count);
  w.u32(s.attachment_count);
  w.u32(s.metadata_count);
  w.u32(s.chunk_count);
  w.u64(s.message_start_time);
  w.u64(s.message_end_time);
  w.u32(static_cast<uint32_t>(s.channel_message_counts.size() * 10));
  for (const auto& [id, n] : s.channel_message_counts) {
    w.u16(id);
    w.u64(n);
  }
}

void encode(ByteWriter& w, const ChunkIndex& c) {
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.chunk_start_offset);
  w.u64(c.chunk_length);
  w.u32(static_cast<uint32_t>(c.message_index_offsets.size() * 10));
  for (const auto& [id, off] : c.message_index_offsets) {
    w.u16(id);
    w.u64(off);
  }
  w.u64(c.message_index_length);
  w.str(c.compression);
  w.u64(c.compressed_size);
  w.u64(c.uncompressed_size);
}

Schema decode_schema(ByteReader r) {
  Schema s;
  s.id = r.u16("schema.id");
  s.name = r.str("schema.name");
  s.encoding = r.str("schema.encoding");
  s.data = r.str("schema.data");
  return s;
}

Channel decode_channel(ByteReader r) {
  Channel c;
  c.id = r.u16("channel.id");
  c.schema_id = r.u16("channel.schema_id");
  c.topic = r.str("channel.topic");
  c.message_encoding = r.str("channel.message_encoding");
  c.metadata = r.string_map("channel.metadata");
  return c;
}

Statistics decode_statistics(ByteReader r) {
  Statistics s;
  s.message_count = r.u64("statistics.message_count");
  s.schema_count = r.u16("statistics.schema_count");
  s.channel_count = r.u32("statistics.channel_count");
  s.attachment_count = r.u32("statistics.attachment_count");
  s.metadata_count = r.u32("statistics.metadata_count");
  s.chunk_count = r.u32("statistics.chunk_count");
  s.message_start_time = r.u64("statistics.message_start_time");
  s.message_end_time = r.u64("statistics.message_end_time");
  const auto bytes = r.u32("statistics.channel_message_counts");
  ByteReader m(r.take(bytes, "statistics.channel_message_counts"), bytes);
  while (m.remaining() > 0) {
    const auto id = m.u16("channel_message_counts.id");
    s.channel_message_counts[id] = m.u64("channel_message_counts.count");
  }
  return s;
}

ChunkIndex decode_chunk_index(ByteReader r) {
  ChunkIndex c;
  c.message_start_time = r.u64("chunk_index.message_start_time");
  c.message_end_time = r.u64("chunk_index.message_end_time");
  c.chunk_start_offset = r.u64("chunk_index.chunk_start_offset");
  c.chunk_length = r.u64("chunk_index.chunk_length");
  const auto bytes = r.u32("chunk_index.message_index_offsets");
  ByteReader m(r.take(bytes, "chunk_index.message_index_offsets"), bytes);
  while (m.remaining() > 0) {
    const auto id = m.u16("message_index_offsets.id");
    c.message_index_offsets[id] = m.u64("message_index_offsets.offset");
  }
  c.message_index_length = r.u64("chunk_index.message_index_length");
  c.compression = r.str("chunk_index.compression");
  c.compressed_size = r.u64("chunk_index.compressed_size");
  c.uncompressed_size = r.u64("chunk_index.uncompressed_size");
  return c;
}

}  // namespace harc::bag
