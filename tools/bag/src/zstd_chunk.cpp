#include "zstd_chunk.hpp"

#include <zstd.h>

#include <string>

#include "harc/bag/mcap_format.hpp"

namespace harc::bag::internal {

std::vector<std::uint8_t> zstd_decompress(const std::uint8_t* data, std::size_t size,
                                          std::uint64_t declared) {
  if (declared > kMaxInflatedChunk) {
    throw BagError("a zstd chunk declares " + std::to_string(declared) +
                   " uncompressed bytes, more than the " + std::to_string(kMaxInflatedChunk) +
                   " this reader inflates");
  }
  // The frame header usually states its size too: a disagreement is refused before allocating.
  const unsigned long long in_frame = ZSTD_getFrameContentSize(data, size);
  if (in_frame == ZSTD_CONTENTSIZE_ERROR) throw BagError("zstd chunk: not a zstd frame");
  if (in_frame != ZSTD_CONTENTSIZE_UNKNOWN && in_frame != declared) {
    throw BagError("a zstd chunk's frame holds " + std::to_string(in_frame) + " bytes, not the " +
                   std::to_string(declared) + " the chunk declares");
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(declared));
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
  if (ZSTD_isError(n)) throw BagError(std::string("zstd chunk: ") + ZSTD_getErrorName(n));
  if (n != declared) {
    throw BagError("a zstd chunk inflates to " + std::to_string(n) + " bytes, not the " +
                   std::to_string(declared) + " it declares");
  }
  return out;
}

std::vector<std::uint8_t> zstd_compress(const std::uint8_t* data, std::size_t size, int level) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(size));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), data, size, level);
  if (ZSTD_isError(n)) throw BagError(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

}  // namespace harc::bag::internal
