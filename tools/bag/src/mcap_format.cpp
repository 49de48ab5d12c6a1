#include "harc/bag/mcap_format.hpp"

#include <zlib.h>

#include <cstring>
#include <type_traits>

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

namespace {

// One field list per record serves both directions: FieldWriter appends each field,
// FieldReader reads it into the record, naming the field in its errors.
struct FieldWriter {
  ByteWriter& w;
  void u16(uint16_t v, const char*) { w.u16(v); }
  void u32(uint32_t v, const char*) { w.u32(v); }
  void u64(uint64_t v, const char*) { w.u64(v); }
  void str(const std::string& v, const char*) { w.str(v); }
  void map(const std::map<std::string, std::string>& m, const char*) { w.map(m); }
  /// u32 byte count, then (u16 id, u64 value) pairs.
  void id_map(const std::map<uint16_t, uint64_t>& m, const char*, const char*, const char*) {
    w.u32(static_cast<uint32_t>(m.size() * 10));
    for (const auto& [id, v] : m) {
      w.u16(id);
      w.u64(v);
    }
  }
};

struct FieldReader {
  ByteReader& r;
  void u16(uint16_t& v, const char* field) { v = r.u16(field); }
  void u32(uint32_t& v, const char* field) { v = r.u32(field); }
  void u64(uint64_t& v, const char* field) { v = r.u64(field); }
  void str(std::string& v, const char* field) { v = r.str(field); }
  void map(std::map<std::string, std::string>& m, const char* field) { m = r.string_map(field); }
  void id_map(std::map<uint16_t, uint64_t>& m, const char* field, const char* id_field,
              const char* value_field) {
    const auto bytes = r.u32(field);
    ByteReader in(r.take(bytes, field), bytes);
    while (in.remaining() > 0) {
      const auto id = in.u16(id_field);
      m[id] = in.u64(value_field);
    }
  }
};

// Fields in file order, one overload of fields() per record; the record is const when writing.
template <class S, class Record>
using IfRecord = std::enable_if_t<std::is_same_v<std::remove_const_t<S>, Record>>;

template <class Io, class S>
IfRecord<S, Schema> fields(Io& io, S& s) {
  io.u16(s.id, "schema.id");
  io.str(s.name, "schema.name");
  io.str(s.encoding, "schema.encoding");
  io.str(s.data, "schema.data");  // bytes: u32 length + data, same layout as a string
}

template <class Io, class C>
IfRecord<C, Channel> fields(Io& io, C& c) {
  io.u16(c.id, "channel.id");
  io.u16(c.schema_id, "channel.schema_id");
  io.str(c.topic, "channel.topic");
  io.str(c.message_encoding, "channel.message_encoding");
  io.map(c.metadata, "channel.metadata");
}

template <class Io, class M>
IfRecord<M, Metadata> fields(Io& io, M& m) {
  io.str(m.name, "metadata.name");
  io.map(m.metadata, "metadata.metadata");
}

template <class Io, class S>
IfRecord<S, Statistics> fields(Io& io, S& s) {
  io.u64(s.message_count, "statistics.message_count");
  io.u16(s.schema_count, "statistics.schema_count");
  io.u32(s.channel_count, "statistics.channel_count");
  io.u32(s.attachment_count, "statistics.attachment_count");
  io.u32(s.metadata_count, "statistics.metadata_count");
  io.u32(s.chunk_count, "statistics.chunk_count");
  io.u64(s.message_start_time, "statistics.message_start_time");
  io.u64(s.message_end_time, "statistics.message_end_time");
  io.id_map(s.channel_message_counts, "statistics.channel_message_counts",
            "channel_message_counts.id", "channel_message_counts.count");
}

template <class Io, class C>
IfRecord<C, ChunkIndex> fields(Io& io, C& c) {
  io.u64(c.message_start_time, "chunk_index.message_start_time");
  io.u64(c.message_end_time, "chunk_index.message_end_time");
  io.u64(c.chunk_start_offset, "chunk_index.chunk_start_offset");
  io.u64(c.chunk_length, "chunk_index.chunk_length");
  io.id_map(c.message_index_offsets, "chunk_index.message_index_offsets",
            "message_index_offsets.id", "message_index_offsets.offset");
  io.u64(c.message_index_length, "chunk_index.message_index_length");
  io.str(c.compression, "chunk_index.compression");
  io.u64(c.compressed_size, "chunk_index.compressed_size");
  io.u64(c.uncompressed_size, "chunk_index.uncompressed_size");
}

template <class Record>
void write_fields(ByteWriter& w, const Record& x) {
  FieldWriter io{w};
  fields(io, x);
}

template <class Record>
Record read_fields(ByteReader& r) {
  Record x;
  FieldReader io{r};
  fields(io, x);
  return x;
}

}  // namespace

void encode(ByteWriter& w, const Schema& s) { write_fields(w, s); }
void encode(ByteWriter& w, const Channel& c) { write_fields(w, c); }
void encode(ByteWriter& w, const Statistics& s) { write_fields(w, s); }
void encode(ByteWriter& w, const ChunkIndex& c) { write_fields(w, c); }
void encode(ByteWriter& w, const Metadata& m) { write_fields(w, m); }
Schema decode_schema(ByteReader r) { return read_fields<Schema>(r); }
Channel decode_channel(ByteReader r) { return read_fields<Channel>(r); }
Statistics decode_statistics(ByteReader r) { return read_fields<Statistics>(r); }
ChunkIndex decode_chunk_index(ByteReader r) { return read_fields<ChunkIndex>(r); }

}  // namespace harc::bag
