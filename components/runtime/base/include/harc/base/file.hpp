#pragma once
// Bounded file input: every file harc reads has a size limit, and only regular files are
// read (a FIFO would block, /dev/zero would never end).

#include <cstddef>
#include <string>

namespace harc {

/// Reads a whole regular file of at most `max_bytes`.
/// @throws IoError (cannot open or read, errno text), FormatError (not a regular file,
///         larger than max_bytes); each message names the file and the limit.
std::string read_file(const std::string& path, std::size_t max_bytes);

}  // namespace harc
