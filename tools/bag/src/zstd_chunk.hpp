#pragma once
// zstd for MCAP chunks (MCAP spec, Chunk: compression "zstd" = one zstd frame of the records),
// the compression of rosbag2's zstd_fast / zstd_small storage presets. Internal to harc::bag.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace harc::bag::internal {

/// The largest chunk a reader inflates: an MCAP chunk declares its uncompressed size, and a
/// damaged or hostile file must not make the reader allocate more than this.
constexpr std::uint64_t kMaxInflatedChunk = 512ull << 20;

/// Inflates one chunk's records. @throws BagError when `declared` exceeds kMaxInflatedChunk,
/// the frame is damaged, or it does not inflate to exactly `declared` bytes.
std::vector<std::uint8_t> zstd_decompress(const std::uint8_t* data, std::size_t size,
                                          std::uint64_t declared);

/// Compresses one chunk's records at zstd `level` (1 fastest .. 19). @throws BagError.
std::vector<std::uint8_t> zstd_compress(const std::uint8_t* data, std::size_t size, int level);

}  // namespace harc::bag::internal
