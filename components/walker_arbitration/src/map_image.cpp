#include "map_image.hpp"

#include <harc/base/error.hpp>
#include <harc/base/file.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cctype>
#include <cstdint>
#include <optional>

#include "harc/walker_arbitration/occupancy_map.hpp"

namespace harc::walker_arbitration::detail {
namespace {

struct Header {
  long long width = 0;
  long long height = 0;
  double max_value = 0.0;
};

/// PGM: "P5"/"P2", then width, height, maxval as decimal tokens, with whitespace and
/// '#' comments between them.
std::optional<Header> pgm_header(const std::string& data, const std::string& path) {
  if (data.size() < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '2')) return std::nullopt;
  std::size_t at = 2;
  auto token = [&](const char* what) -> long long {
    while (at < data.size()) {
      if (data[at] == '#') {
        while (at < data.size() && data[at] != '\n') ++at;
      } else if (std::isspace(static_cast<unsigned char>(data[at]))) {
        ++at;
      } else {
        break;
      }
    }
    long long value = 0;
    int digits = 0;
    while (at < data.size() && std::isdigit(static_cast<unsigned char>(data[at]))) {
      if (++digits > 9) throw FormatError(str(path, ": PGM ", what, " has too many digits"));
      value = value * 10 + (data[at++] - '0');
    }
    if (digits == 0) throw FormatError(str(path, ": PGM header has no ", what));
    return value;
  };
  Header h;
  h.width = token("width");
  h.height = token("height");
  const long long max_value = token("maxval");
  if (max_value < 1 || max_value > 65535) {
    throw FormatError(str(path, ": PGM maxval ", max_value, " is outside 1..65535"));
  }
  h.max_value = static_cast<double>(max_value);
  return h;
}

/// PNG: the signature, then the IHDR chunk with width and height as big-endian uint32.
std::optional<Header> png_header(const std::string& data, const std::string& path) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (data.size() < 8 || data.compare(0, 8, kSignature, 8) != 0) return std::nullopt;
  if (data.size() < 24 || data.compare(12, 4, "IHDR") != 0) {
    throw FormatError(str(path, ": PNG without an IHDR header"));
  }
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(data[at + i]);
    return static_cast<long long>(v);
  };
  Header h;
  h.width = be32(16);
  h.height = be32(20);
  h.max_value = 0.0;  // from the decoded depth
  return h;
}

}  // namespace

MapImage read_map_image(const std::string& path) {
  const std::string data = read_file(path, kMaxMapImageBytes);
  std::optional<Header> header = pgm_header(data, path);
  if (!header) header = png_header(data, path);
  if (!header) throw FormatError(str(path, ": not a PGM (P5, P2) or PNG image"));
  if (header->width < 1 || header->height < 1 || header->width > kMaxMapSide ||
      header->height > kMaxMapSide ||
      static_cast<unsigned long long>(header->width * header->height) > kMaxMapCells) {
    throw FormatError(str(path, ": image of ", header->width, "x", header->height,
                          " cells; a map may have 1..", kMaxMapSide, " a side and at most ",
                          kMaxMapCells, " cells"));
  }
  const cv::Mat raw(1, static_cast<int>(data.size()), CV_8U,
                    const_cast<char*>(data.data()));  // imdecode only reads it
  MapImage image;
  try {
    image.pixels = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw FormatError(str(path, ": cannot decode the image: ", e.what()));
  }
  if (image.pixels.empty() || image.pixels.cols != header->width ||
      image.pixels.rows != header->height) {
    throw FormatError(str(path, ": cannot decode the image (truncated or corrupt)"));
  }
  const int depth = image.pixels.depth();
  if (depth != CV_8U && depth != CV_16U) {
    throw FormatError(str(path, ": unsupported pixel depth (8 or 16 bit only)"));
  }
  image.max_value = header->max_value > 0 ? header->max_value : (depth == CV_16U ? 65535.0 : 255.0);
  return image;
}

}  // namespace harc::walker_arbitration::detail
