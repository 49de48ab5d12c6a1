#include "harc/can/cannelloni.hpp"

#include <cstring>

#include "harc/can/byte_io.hpp"
#include "harc/can/error.hpp"

namespace harc::can::cannelloni {
namespace {

std::size_t payload_bytes(const CanFrame& f) { return f.rtr ? 0 : f.len; }

enum class FrameParse { kOk, kNeedMore, kInvalid };

// Parses one frame at p[0..n); on kOk sets `used`. Shared by the packet and stream decoders.
FrameParse parse_frame(const uint8_t* p, std::size_t n, CanFrame& f, std::size_t& used,
                       std::string& why) {
  if (n < 5) return FrameParse::kNeedMore;
  f = CanFrame{};
  f.set_raw_id(bytes::get_be32(p));
  const uint8_t len_byte = p[4];
  std::size_t pos = 5;
  f.fd = (len_byte & kFdLenFlag) != 0;
  f.len = static_cast<uint8_t>(len_byte & ~kFdLenFlag);
  if (f.fd) {
    if (n < 6) return FrameParse::kNeedMore;
    f.fd_flags = p[5];
    pos = 6;
  }
  if (auto bad = validate(f)) {
    why = *bad;
    return FrameParse::kInvalid;
  }
  const std::size_t data = payload_bytes(f);
  if (n < pos + data) return FrameParse::kNeedMore;
  std::memcpy(f.data.data(), p + pos, data);
  used = pos + data;
  return FrameParse::kOk;
}

}  // namespace

std::size_t encoded_size(const CanFrame& f) { return 5 + (f.fd ? 1 : 0) + payload_bytes(f); }

void append_frame(std::vector<uint8_t>& out, const CanFrame& f) {
  if (auto bad = validate(f)) throw InvalidArgument("cannelloni: cannot encode frame: " + *bad);
  const std::size_t at = out.size();
  out.resize(at + encoded_size(f));
  uint8_t* p = out.data() + at;
  bytes::put_be32(p, f.raw_id());
  p[4] = static_cast<uint8_t>(f.len | (f.fd ? kFdLenFlag : 0));
  std::size_t pos = 5;
  if (f.fd) p[pos++] = f.fd_flags;
  std::memcpy(p + pos, f.data.data(), payload_bytes(f));
}

std::vector<uint8_t> encode_packet(uint8_t seq, const CanFrame* frames, std::size_t n,
                                   uint8_t opcode) {
  if (n > 0xFFFF) throw InvalidArgument("cannelloni: a packet holds at most 65535 frames");
  std::vector<uint8_t> out(kHeaderSize);
  out[0] = kVersion;
  out[1] = opcode;
  out[2] = seq;
  bytes::put_be16(&out[3], static_cast<uint16_t>(n));
  for (std::size_t i = 0; i < n; ++i) append_frame(out, frames[i]);
  return out;
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kTooShort: return "packet shorter than the 5-byte header";
    case DecodeStatus::kBadVersion: return "unsupported cannelloni version";
    case DecodeStatus::kBadOpcode: return "unknown cannelloni opcode";
    case DecodeStatus::kTruncated: return "packet truncated";
    case DecodeStatus::kInvalidFrame: return "invalid frame in packet";
    case DecodeStatus::kTrailingBytes: return "trailing bytes after the last frame";
  }
  return "?";
}

DecodedPacket decode_packet(const uint8_t* data, std::size_t size) {
  DecodedPacket r;
  // A packet is one unit: frames decoded before the fault are dropped with it (an EMCY
  // followed by junk must not reach the master).
  auto fail = [&r](DecodeStatus s, std::string why) {
    r.status = s;
    r.opcode = kOpInvalid;
    r.frames.clear();
    r.error = std::string(to_string(s)) + (why.empty() ? "" : ": " + why);
    return r;
  };
  if (size < kHeaderSize) return fail(DecodeStatus::kTooShort, std::to_string(size) + " bytes");
  if (data[0] != kVersion) {
    return fail(DecodeStatus::kBadVersion, "version " + std::to_string(data[0]));
  }
  const uint8_t opcode = data[1];
  r.seq = data[2];
  if (opcode > kOpNack) return fail(DecodeStatus::kBadOpcode, "opcode " + std::to_string(opcode));
  const std::size_t count = bytes::get_be16(data + 3);
  // Each frame takes at least 5 bytes: a count the bytes cannot hold is refused before any
  // allocation.
  if (count > (size - kHeaderSize) / 5) {
    return fail(DecodeStatus::kTruncated,
                std::to_string(count) + " frames announced in " + std::to_string(size) + " bytes");
  }
  r.frames.reserve(count);
  std::size_t pos = kHeaderSize;
  for (std::size_t i = 0; i < count; ++i) {
    CanFrame f;
    std::size_t used = 0;
    std::string why;
    switch (parse_frame(data + pos, size - pos, f, used, why)) {
      case FrameParse::kNeedMore:
        return fail(DecodeStatus::kTruncated, "frame " + std::to_string(i + 1) + " of " +
                                                  std::to_string(count) + " incomplete");
      case FrameParse::kInvalid:
        return fail(DecodeStatus::kInvalidFrame, "frame " + std::to_string(i + 1) + ": " + why);
      case FrameParse::kOk:
        r.frames.push_back(f);
        pos += used;
        break;
    }
  }
  if (pos != size) {
    return fail(DecodeStatus::kTrailingBytes, std::to_string(size - pos) + " bytes");
  }
  r.opcode = opcode;
  return r;
}

bool StreamDecoder::feed(const uint8_t* data, std::size_t n, std::vector<CanFrame>& out) {
  if (failed()) return false;
  buf_.insert(buf_.end(), data, data + n);
  std::size_t pos = 0;
  if (!handshake_done_) {
    const std::size_t hs = kTcpHandshake.size();
    const std::size_t have = buf_.size() < hs ? buf_.size() : hs;
    if (std::memcmp(buf_.data(), kTcpHandshake.data(), have) != 0) {
      error_ = "cannelloni TCP: peer did not send the CANNELLONIv1 handshake";
      return false;
    }
    if (buf_.size() < hs) return true;
    handshake_done_ = true;
    pos = hs;
  }
  for (;;) {
    CanFrame f;
    std::size_t used = 0;
    std::string why;
    const FrameParse r = parse_frame(buf_.data() + pos, buf_.size() - pos, f, used, why);
    if (r == FrameParse::kNeedMore) break;
    if (r == FrameParse::kInvalid) {
      error_ = "cannelloni TCP: invalid frame in stream: " + why;
      buf_.clear();
      return false;
    }
    out.push_back(f);
    pos += used;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos));
  return true;
}

}  // namespace harc::can::cannelloni
