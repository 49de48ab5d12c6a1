#pragma once
// 8-bit class-index PNGs through libpng: OpenCV expands a palette PNG to colours, which would
// lose the indices, so the map images are read and written here. The header (IHDR) is checked
// by hand against the grid bounds before libpng decodes anything.

#include <cstdint>
#include <string>
#include <vector>

#include "harc/semantic_prior/classes.hpp"

namespace harc::semantic_prior::detail {

struct IndexImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major, row 0 the top row
  bool palette = false;              ///< the file was a palette PNG
};

/// Reads an 8-bit (or 1/2/4-bit) greyscale PNG or a palette PNG as raw indices.
/// @throws IoError (cannot read), FormatError naming the file: not a PNG, over the bounds,
///         a wrong image type (RGB, grey + alpha, 16 bit), corrupt data.
IndexImage read_index_png(const std::string& path);
/// The same over bytes in memory; `source` names them in messages.
IndexImage decode_index_png(const std::string& data, const std::string& source);

/// Writes an 8-bit greyscale PNG, or with `palette` a palette PNG whose colours are
/// class_colours() (the indices are the same either way).
/// @throws IoError when the file cannot be written.
void write_index_png(const std::string& path, const IndexImage& image, bool palette);

}  // namespace harc::semantic_prior::detail
