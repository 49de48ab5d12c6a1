#pragma once
// Prior layers as NumPy .npy files: float32, little-endian, C order, shape (H, W), format
// version 1.0 (https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html):
//
//   "\x93NUMPY" 0x01 0x00  uint16 LE header length  header  raw data
//
// the header an ASCII Python dict {'descr': '<f4', 'fortran_order': False, 'shape': (H, W), }
// padded with spaces and ended by '\n' so that magic + length + header is a multiple of 64
// bytes. No packaged C++ library reads this on Debian 12, so it is done here, strictly: the
// reader accepts versions 1.0, 2.0 (uint32 header length) and 3.0, the descriptors '<f4' (and
// '|f4' is refused, as is any other type), C order only, two dimensions within the grid
// bounds, and exactly H·W·4 data bytes; anything else is a FormatError naming the file and
// what is wrong. `numpy.load` reads what `write_npy` writes.

#include <string>

#include "harc/semantic_prior/grid.hpp"

namespace harc::semantic_prior {

/// Writes `grid` as a version 1.0 .npy file (replacing `path`).
/// @throws IoError when the file cannot be written.
void write_npy(const std::string& path, const FloatGrid& grid);

/// Reads a float32 2-D .npy file. Non-finite values are kept (a prior has none; callers that
/// need finite values check).
/// @throws IoError (cannot read), FormatError (malformed header, other dtype, Fortran order,
///         not 2-D, too large, truncated or trailing data), each naming the file.
FloatGrid read_npy(const std::string& path);

/// The same, from bytes in memory; `source` names them in messages.
FloatGrid parse_npy(const std::string& bytes, const std::string& source);
std::string serialise_npy(const FloatGrid& grid);

}  // namespace harc::semantic_prior
