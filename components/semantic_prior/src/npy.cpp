#include "harc/semantic_prior/npy.hpp"

#include <harc/base/error.hpp>
#include <harc/base/file.hpp>

#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <vector>

namespace harc::semantic_prior {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;
/// A header is a short dict; NumPy itself writes under 128 bytes for 2-D arrays.
constexpr std::size_t kMaxHeaderBytes = 4096;

static_assert(sizeof(float) == 4, "float32 is float");

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// A strict reader of the header dict: {'descr': '<f4', 'fortran_order': False,
/// 'shape': (H, W), } with keys in any order, each exactly once.
class HeaderParser {
 public:
  HeaderParser(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  void parse(std::string& descr, bool& fortran, std::vector<long long>& shape) {
    bool seen_descr = false;
    bool seen_fortran = false;
    bool seen_shape = false;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = string_literal();
      expect(':');
      if (key == "descr") {
        if (seen_descr) fail("key 'descr' given twice");
        descr = string_literal();
        seen_descr = true;
      } else if (key == "fortran_order") {
        if (seen_fortran) fail("key 'fortran_order' given twice");
        fortran = boolean();
        seen_fortran = true;
      } else if (key == "shape") {
        if (seen_shape) fail("key 'shape' given twice");
        shape = tuple();
        seen_shape = true;
      } else {
        fail("unknown key '" + key + "' (expected descr, fortran_order, shape)");
      }
      skip_space();
      if (peek() == ',') {
        ++at_;
        continue;
      }
      if (peek() != '}') fail("expected ',' or '}'");
    }
    ++at_;
    skip_space();
    if (at_ != s_.size()) fail("text after the closing '}'");
    if (!seen_descr) fail("key 'descr' missing");
    if (!seen_fortran) fail("key 'fortran_order' missing");
    if (!seen_shape) fail("key 'shape' missing");
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw FormatError(str(source_, ": npy header, at byte ", at_, ": ", why));
  }
  char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
  void skip_space() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\n')) ++at_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail(str("expected '", c, "'"));
    ++at_;
  }
  std::string string_literal() {
    skip_space();
    const char quote = peek();
    if (quote != '\'' && quote != '"') fail("expected a quoted string");
    ++at_;
    std::string out;
    while (at_ < s_.size() && s_[at_] != quote) {
      if (s_[at_] == '\\') fail("escapes are not supported in a header string");
      out += s_[at_++];
    }
    if (at_ >= s_.size()) fail("unterminated string");
    ++at_;
    return out;
  }
  bool boolean() {
    skip_space();
    if (s_.compare(at_, 4, "True") == 0) {
      at_ += 4;
      return true;
    }
    if (s_.compare(at_, 5, "False") == 0) {
      at_ += 5;
      return false;
    }
    fail("expected True or False");
  }
  std::vector<long long> tuple() {
    expect('(');
    std::vector<long long> dims;
    while (true) {
      skip_space();
      if (peek() == ')') break;
      if (!std::isdigit(static_cast<unsigned char>(peek()))) fail("expected a dimension");
      long long v = 0;
      int digits = 0;
      while (std::isdigit(static_cast<unsigned char>(peek()))) {
        if (++digits > 12) fail("dimension has too many digits");
        v = v * 10 + (s_[at_++] - '0');
      }
      dims.push_back(v);
      if (dims.size() > 8) fail("too many dimensions");
      skip_space();
      if (peek() == ',') {
        ++at_;
        continue;
      }
      if (peek() != ')') fail("expected ',' or ')' in shape");
    }
    ++at_;
    return dims;
  }

  const std::string& s_;
  const std::string& source_;
  std::size_t at_ = 0;
};

std::uint32_t read_le(const std::string& b, std::size_t at, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n; ++i)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}

}  // namespace

std::string serialise_npy(const FloatGrid& grid) {
  std::string dict = str("{'descr': '<f4', 'fortran_order': False, 'shape': (", grid.height, ", ",
                         grid.width, "), }");
  const std::size_t unpadded = kMagicSize + 2 + 2 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string out(kMagic, kMagicSize);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>((dict.size() >> 8) & 0xff);
  out += dict;
  const std::size_t data_at = out.size();
  out.resize(data_at + grid.values.size() * 4);
  if (host_is_little_endian()) {
    std::memcpy(&out[data_at], grid.values.data(), grid.values.size() * 4);
  } else {
    for (std::size_t i = 0; i < grid.values.size(); ++i) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, &grid.values[i], 4);
      for (std::size_t k = 0; k < 4; ++k)
        out[data_at + 4 * i + k] = static_cast<char>(bits >> (8 * k));
    }
  }
  return out;
}

void write_npy(const std::string& path, const FloatGrid& grid) {
  const std::string bytes = serialise_npy(grid);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw IoError(str(path, ": cannot write the .npy file"));
}

FloatGrid parse_npy(const std::string& bytes, const std::string& source) {
  if (bytes.size() < kMagicSize + 4 || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    throw FormatError(str(source, ": not a .npy file (no \\x93NUMPY magic)"));
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  if (major < 1 || major > 3 || minor != 0) {
    throw FormatError(str(source, ": .npy format version ", major, ".", minor,
                          " (this reader knows 1.0, 2.0, 3.0)"));
  }
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  if (bytes.size() < 8 + length_bytes) throw FormatError(str(source, ": truncated .npy header"));
  const std::size_t header_len = read_le(bytes, 8, length_bytes);
  const std::size_t header_at = 8 + length_bytes;
  if (header_len > kMaxHeaderBytes) {
    throw FormatError(
        str(source, ": npy header of ", header_len, " bytes (at most ", kMaxHeaderBytes, ")"));
  }
  if (bytes.size() < header_at + header_len) {
    throw FormatError(str(source, ": truncated .npy header (", header_len, " bytes announced, ",
                          bytes.size() - header_at, " present)"));
  }
  std::string header = bytes.substr(header_at, header_len);
  if (header.empty() || header.back() != '\n') {
    throw FormatError(str(source, ": npy header does not end with a newline"));
  }
  for (char c : header) {
    if (static_cast<unsigned char>(c) >= 0x80 || (c < 0x20 && c != '\n' && c != '\t')) {
      throw FormatError(str(source, ": npy header is not printable ASCII"));
    }
  }
  std::string descr;
  bool fortran = false;
  std::vector<long long> shape;
  HeaderParser(header, source).parse(descr, fortran, shape);
  if (descr != "<f4") {
    throw FormatError(str(source, ": dtype '", descr, "'; a prior layer is float32 ('<f4')"));
  }
  if (fortran) throw FormatError(str(source, ": Fortran order; a prior layer is C order"));
  if (shape.size() != 2) {
    throw FormatError(str(source, ": ", shape.size(), "-D array; a prior layer is 2-D (H, W)"));
  }
  const long long rows = shape[0];
  const long long cols = shape[1];
  if (rows < 1 || cols < 1 || rows > kMaxGridSide || cols > kMaxGridSide ||
      static_cast<unsigned long long>(rows * cols) > kMaxGridCells) {
    throw FormatError(str(source, ": shape (", rows, ", ", cols, "); a layer has 1..", kMaxGridSide,
                          " a side and at most ", kMaxGridCells, " cells"));
  }
  const std::size_t data_at = header_at + header_len;
  const std::size_t expected = static_cast<std::size_t>(rows * cols) * 4;
  if (bytes.size() - data_at != expected) {
    throw FormatError(str(source, ": ", bytes.size() - data_at, " data bytes for shape (", rows,
                          ", ", cols, "), expected ", expected));
  }
  FloatGrid grid(static_cast<int>(rows), static_cast<int>(cols));
  if (host_is_little_endian()) {
    std::memcpy(grid.values.data(), bytes.data() + data_at, expected);
  } else {
    for (std::size_t i = 0; i < grid.values.size(); ++i) {
      const std::uint32_t bits = read_le(bytes, data_at + 4 * i, 4);
      std::memcpy(&grid.values[i], &bits, 4);
    }
  }
  return grid;
}

FloatGrid read_npy(const std::string& path) {
  return parse_npy(read_file(path, 64 + 4096 + kMaxGridCells * 4), path);
}

}  // namespace harc::semantic_prior
