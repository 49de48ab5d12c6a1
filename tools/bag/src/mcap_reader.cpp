#include "harc/bag/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "zstd_chunk.hpp"

namespace harc::bag {
namespace {

constexpr std::size_t kRecordHead = 9;                   // opcode + u64 length
constexpr std::size_t kFooterRecord = kRecordHead + 20;  // + summary_start, offset, crc

std::string at(uint64_t offset) { return "byte " + std::to_string(offset); }

std::string hex(unsigned v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%02x", v);
  return b;
}

}  // namespace

McapReader::McapReader(const std::string& path) : path_(path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses anything but
  // a regular file (a FIFO or a device has no end to seek to).
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw BagError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const bool dir = S_ISDIR(st.st_mode);
    ::close(fd);
    throw BagError(path + (dir ? ": is a directory, not a bag file" : ": not a regular file"));
  }
  file_ = ::fdopen(fd, "rb");
  if (!file_) {
    ::close(fd);
    throw BagError(path + ": cannot open: " + std::strerror(errno));
  }
  summary_.file_size = static_cast<uint64_t>(st.st_size);
  uint8_t magic[8];
  if (!read_at(0, magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0) {
    std::fclose(file_);
    file_ = nullptr;
    throw BagError(path + ": not an MCAP file (the first 8 bytes are not the MCAP magic)");
  }
}

McapReader::~McapReader() {
  if (file_) std::fclose(file_);
}

bool McapReader::read_at(uint64_t offset, void* out, std::size_t size) {
  if (offset + size > summary_.file_size) return false;
  if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0) return false;
  return std::fread(out, 1, size, file_) == size;
}

const BagSummary& McapReader::summary() {
  if (!have_summary_) {
    if (!read_summary_section()) {
      summary_.from_summary = false;
      summary_.statistics = Statistics{};
      scan(nullptr);
    }
    have_summary_ = true;
  }
  return summary_;
}

bool McapReader::read_summary_section() {
  const uint64_t size = summary_.file_size;
  if (size < 8 + kFooterRecord + 8) return false;
  uint8_t tail[kFooterRecord + 8];
  if (!read_at(size - sizeof tail, tail, sizeof tail)) return false;
  if (std::memcmp(tail + kFooterRecord, kMagic, 8) != 0) return false;
  ByteReader f(tail, kFooterRecord);
  if (f.u8("footer.opcode") != static_cast<uint8_t>(Op::kFooter) || f.u64("footer.length") != 20) {
    return false;
  }
  const uint64_t summary_start = f.u64("footer.summary_start");
  const uint64_t summary_offset_start = f.u64("footer.summary_offset_start");
  const uint32_t crc = f.u32("footer.summary_crc");
  const uint64_t footer_at = size - sizeof tail;
  if (summary_start == 0 || summary_start >= footer_at || summary_offset_start > footer_at) {
    return false;  // no summary: fall back to a scan
  }
  // The CRC covers the summary up to and including the footer's summary_offset_start.
  std::vector<uint8_t> s(footer_at + kRecordHead + 16 - summary_start);
  if (!read_at(summary_start, s.data(), s.size())) return false;
  if (crc != 0 && crc32(0, s.data(), s.size()) != crc) return false;
  try {
    ByteReader r(s.data(), footer_at - summary_start);
    bool stats = false;
    while (r.remaining() > 0) {
      const auto op = static_cast<Op>(r.u8("opcode"));
      const auto len = r.u64("length");
      ByteReader body(r.take(len, "record"), len);
      switch (op) {
        case Op::kSchema: {
          auto x = decode_schema(body);
          summary_.schemas[x.id] = std::move(x);
          break;
        }
        case Op::kChannel: {
          auto x = decode_channel(body);
          summary_.channels[x.id] = std::move(x);
          break;
        }
        case Op::kStatistics:
          summary_.statistics = decode_statistics(body);
          stats = true;
          break;
        case Op::kChunkIndex: summary_.chunks.push_back(decode_chunk_index(body)); break;
        default: break;  // indexes we do not use, summary offsets, future records
      }
    }
    if (!stats) return false;  // counts would need a scan anyway
  } catch (const BagError&) {
    summary_.schemas.clear();
    summary_.channels.clear();
    summary_.chunks.clear();
    return false;
  }
  // Profile and library live in the header at the start.
  try {
    uint8_t head[kRecordHead];
    if (read_at(8, head, sizeof head)) {
      ByteReader h(head, sizeof head);
      if (h.u8("opcode") == static_cast<uint8_t>(Op::kHeader)) {
        const auto len = h.u64("length");
        if (len < (1u << 20)) {
          std::vector<uint8_t> b(len);
          if (read_at(8 + kRecordHead, b.data(), b.size())) {
            ByteReader hb(b.data(), b.size());
            summary_.profile = hb.str("header.profile");
            summary_.library = hb.str("header.library");
          }
        }
      }
    }
  } catch (const BagError&) {
  }
  summary_.from_summary = true;
  return true;
}

uint64_t McapReader::read_messages(const std::function<bool(const MessageView&)>& on_message) {
  summary();  // so that channels from the summary are known even before their records
  summary_.problem.clear();
  summary_.problems = 0;
  return scan(&on_message);
}

uint64_t McapReader::scan(const std::function<bool(const MessageView&)>* on_message) {
  const bool counting = on_message == nullptr;  // a summary scan counts; a read delivers
  uint64_t delivered = 0;
  bool stop = false;
  auto& st = summary_.statistics;
  // Keeps the first problem's text and counts them all; see BagSummary::problem.
  const auto note = [&](const std::string& what) {
    if (summary_.problems++ == 0) summary_.problem = what;
  };
  // Handles one record found at `offset` (top level or inside a chunk).
  const auto handle = [&](Op op, ByteReader body, uint64_t offset) {
    switch (op) {
      case Op::kHeader:
        summary_.profile = body.str("header.profile");
        summary_.library = body.str("header.library");
        break;
      case Op::kSchema: {
        auto x = decode_schema(body);
        summary_.schemas[x.id] = std::move(x);
        if (counting) st.schema_count = static_cast<uint16_t>(summary_.schemas.size());
        break;
      }
      case Op::kChannel: {
        auto x = decode_channel(body);
        summary_.channels[x.id] = std::move(x);
        if (counting) st.channel_count = static_cast<uint32_t>(summary_.channels.size());
        break;
      }
      case Op::kMessage: {
        MessageView m;
        const auto id = body.u16("message.channel_id");
        m.sequence = body.u32("message.sequence");
        m.log_time = body.u64("message.log_time");
        m.publish_time = body.u64("message.publish_time");
        m.size = body.remaining();
        m.data = body.take(m.size, "message.data");
        auto it = summary_.channels.find(id);
        if (it == summary_.channels.end()) {
          throw BagError("message at " + at(offset) + " names unknown channel " +
                         std::to_string(id));
        }
        m.channel = &it->second;
        if (counting) {
          if (st.message_count == 0 || m.log_time < st.message_start_time)
            st.message_start_time = m.log_time;
          st.message_end_time = std::max(st.message_end_time, m.log_time);
          ++st.message_count;
          ++st.channel_message_counts[id];
        } else {
          ++delivered;
          if (!(*on_message)(m)) stop = true;
        }
        break;
      }
      default: break;  // indexes, attachments, metadata, unknown opcodes: skipped per spec
    }
  };
  // Walks records inside a chunk's (uncompressed) record bytes; a cut-off tail is reported.
  const auto chunk_records = [&](const uint8_t* p, std::size_t n, uint64_t base, bool cut) {
    ByteReader r(p, n);
    std::size_t pos = 0;
    while (!stop && r.remaining() >= kRecordHead) {
      const auto op = static_cast<Op>(r.u8("opcode"));
      const auto len = r.u64("length");
      if (len > r.remaining()) {
        if (!cut)
          note("a record inside the chunk at " + at(base) +
               " overruns it; skipped the rest of the chunk");
        break;
      }
      const auto* body = r.take(len, "record");
      try {  // the record's frame is intact: a bad one is skipped, the chunk read on
        handle(op, ByteReader(body, len), base + pos);
      } catch (const BagError& e) {
        note("bad record (opcode " + hex(static_cast<unsigned>(op)) + ") inside the chunk at " +
             at(base) + ": " + e.what() + "; skipped it");
      }
      pos += kRecordHead + len;
    }
  };

  uint64_t offset = 8;
  const uint64_t size = summary_.file_size;
  std::vector<uint8_t> buf;
  if (counting) st.chunk_count = 0;
  try {
    while (!stop) {
      uint8_t head[kRecordHead];
      if (offset == size) {
        note("file ends at " + at(offset) + " without a Data End record (not closed)");
        break;
      }
      if (!read_at(offset, head, sizeof head)) {
        note("truncated at " + at(size) + ": a record header at " + at(offset) + " is cut off");
        break;
      }
      ByteReader h(head, sizeof head);
      const auto op = static_cast<Op>(h.u8("opcode"));
      const auto len = h.u64("length");
      if (op == Op::kDataEnd || op == Op::kFooter) break;  // end of the data section
      const uint64_t avail = size - offset - kRecordHead;
      const bool cut = len > avail;
      const std::size_t n = static_cast<std::size_t>(cut ? avail : len);
      if (op != Op::kChunk && cut) {
        note("truncated at " + at(size) + ": the record (opcode " + hex(static_cast<unsigned>(op)) +
             ") at " + at(offset) + " declares " + std::to_string(len) + " bytes, " +
             std::to_string(avail) + " remain");
        break;
      }
      buf.resize(n);
      if (n > 0 && !read_at(offset + kRecordHead, buf.data(), n)) {
        note("read error at " + at(offset));
        break;
      }
      try {
        if (op == Op::kChunk) {
          ByteReader c(buf.data(), n);
          c.u64("chunk.message_start_time");
          c.u64("chunk.message_end_time");
          const auto uncompressed = c.u64("chunk.uncompressed_size");
          const auto crc = c.u32("chunk.uncompressed_crc");
          const auto compression = c.str("chunk.compression");
          const auto records_len = c.u64("chunk.records_length");
          std::size_t have = std::min<std::size_t>(c.remaining(), records_len);
          const uint8_t* records = c.take(have, "chunk.records");
          std::vector<uint8_t> inflated;  // the records of a zstd chunk (rosbag2's presets)
          if (compression == "zstd") {
            if (cut) throw BagError("the zstd chunk at " + at(offset) + " is cut off");
            inflated = internal::zstd_decompress(records, have, uncompressed);
            records = inflated.data();
            have = inflated.size();
          } else if (!compression.empty()) {
            throw BagError("chunk at " + at(offset) + " uses compression '" + compression +
                           "', which this reader does not support (only zstd)");
          } else if (!cut && (records_len != uncompressed || have != records_len)) {
            throw BagError("chunk at " + at(offset) + " has inconsistent sizes");
          }
          if (!cut && crc != 0 && crc32(0, records, have) != crc) {
            note("chunk at " + at(offset) + " fails its CRC; skipped it");
          } else {
            const uint64_t before = counting ? st.message_count : delivered;
            chunk_records(records, have, offset, cut);
            if (counting) ++st.chunk_count;
            if (cut) {
              const uint64_t got = (counting ? st.message_count : delivered) - before;
              note("truncated at " + at(size) + " inside the chunk at " + at(offset) +
                   " (declares " + std::to_string(len) + " bytes, " + std::to_string(avail) +
                   " remain); recovered " + std::to_string(got) + " messages from its intact part");
              break;
            }
          }
        } else {
          handle(op, ByteReader(buf.data(), n), offset);
        }
      } catch (const BagError& e) {  // the record's frame is intact: skip it, read on
        note("damaged record (opcode " + hex(static_cast<unsigned>(op)) + ") at " + at(offset) +
             ": " + e.what() + "; skipped it");
      }
      offset += kRecordHead + len;
    }
  } catch (const BagError& e) {
    note(std::string("damaged at ") + at(offset) + ": " + e.what());
  }
  if (summary_.problems > 1) {
    summary_.problem += " (and " + std::to_string(summary_.problems - 1) + " more problems)";
  }
  return delivered;
}

}  // namespace harc::bag
