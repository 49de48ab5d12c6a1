#pragma once
// Big-endian byte helpers shared by every UR socket codec (RTDE, primary, External Control)
// and by the UR controller simulator. All multi-byte values on the UR sockets are big-endian
// (ur-protocols.md). Readers never throw: a short buffer sets a sticky failure flag, so a
// codec reads a whole layout and checks ok() once. Also the words for the framing outcomes
// the codecs' Status enums share.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace harc::ur {

/// Appends big-endian values to a growing byte buffer.
class ByteWriter {
 public:
  void u8(uint8_t v) { buf_.push_back(v); }
  void i8(int8_t v) { u8(static_cast<uint8_t>(v)); }
  void u16(uint16_t v) { put(v, 2); }
  void u32(uint32_t v) { put(v, 4); }
  void i32(int32_t v) { put(static_cast<uint32_t>(v), 4); }
  void u64(uint64_t v) { put(v, 8); }
  void f32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u32(bits);
  }
  void f64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void bytes(std::string_view s) { buf_.insert(buf_.end(), s.begin(), s.end()); }
  void bytes(const uint8_t* p, size_t n) { buf_.insert(buf_.end(), p, p + n); }
  /// Overwrites a big-endian uint16 at `pos` (used for a size field written before the body).
  void patch_u16(size_t pos, uint16_t v) {
    buf_.at(pos) = static_cast<uint8_t>(v >> 8);
    buf_.at(pos + 1) = static_cast<uint8_t>(v);
  }
  void patch_u32(size_t pos, uint32_t v) {
    for (int i = 0; i < 4; ++i)
      buf_.at(pos + static_cast<size_t>(i)) = static_cast<uint8_t>(v >> (24 - 8 * i));
  }
  size_t size() const { return buf_.size(); }
  const std::vector<uint8_t>& data() const { return buf_; }
  std::vector<uint8_t> take() { return std::move(buf_); }

 private:
  void put(uint64_t v, int n) {
    for (int i = n - 1; i >= 0; --i) buf_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> buf_;
};

/// Reads big-endian values from a fixed buffer; any read past the end fails (sticky).
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : p_(data), n_(size) {}
  explicit ByteReader(const std::vector<uint8_t>& v) : ByteReader(v.data(), v.size()) {}

  uint8_t u8() { return static_cast<uint8_t>(get(1)); }
  int8_t i8() { return static_cast<int8_t>(u8()); }
  uint16_t u16() { return static_cast<uint16_t>(get(2)); }
  uint32_t u32() { return static_cast<uint32_t>(get(4)); }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  uint64_t u64() { return get(8); }
  float f32() {
    uint32_t bits = u32();
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  double f64() {
    uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// Reads `len` raw bytes as a string (empty and failed when short).
  std::string str(size_t len) {
    if (!need(len)) return {};
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  std::string rest() { return str(remaining()); }
  void skip(size_t len) {
    if (need(len)) pos_ += len;
  }

  bool ok() const { return ok_; }
  size_t remaining() const { return ok_ ? n_ - pos_ : 0; }
  size_t position() const { return pos_; }

 private:
  bool need(size_t len) {
    if (!ok_ || n_ - pos_ < len) {
      ok_ = false;
      return false;
    }
    return true;
  }
  uint64_t get(size_t len) {
    if (!need(len)) return 0;
    uint64_t v = 0;
    for (size_t i = 0; i < len; ++i) v = (v << 8) | p_[pos_ + i];
    pos_ += len;
    return v;
  }
  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
  bool ok_ = true;
};

/// Text of the framing outcomes that every UR codec's Status shares (kOk, kIncomplete,
/// kMalformed, kTruncated); nullptr for the codec's own values, which its to_string() names.
template <class Status>
const char* framing_status_text(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kIncomplete: return "incomplete";
    case Status::kMalformed: return "malformed size";
    case Status::kTruncated: return "truncated";
    default: return nullptr;
  }
}

}  // namespace harc::ur
