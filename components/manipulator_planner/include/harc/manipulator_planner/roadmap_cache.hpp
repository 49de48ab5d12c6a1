#pragma once
// The roadmap on disk, keyed by what it was built from: a 64-bit FNV-1a hash of the format
// version, the cell file's bytes and every RoadmapOptions field. A cached file is used only
// when it is intact (magic, version, sizes, indices within range, finite values, checksum
// over the whole payload) and its key matches; a changed cell file or option rebuilds it
// (reported as kRebuiltStale); a damaged file is rebuilt with a warning (kRebuiltDamaged),
// never trusted. Writes go to a temporary file renamed into place, so a crash mid-write
// leaves the old file or none.
//
// File (little-endian): "HARCRMAP", u32 version, u64 key, u32 nodes, u32 edges, u32 named,
// nodes × 6 f64, edges × 2 u32, named × (u32 node, u32 name length, name bytes), u64 FNV-1a
// of everything before it.
#include "harc/manipulator_planner/roadmap.hpp"

#include <harc/base/diagnostics.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace harc::manipulator_planner {

constexpr std::uint32_t kRoadmapFormatVersion = 1;

/// FNV-1a 64 of the version, the cell file's content and the options.
std::uint64_t roadmap_key(const std::string& cell_file_content, const RoadmapOptions& options);

std::string encode_roadmap(const Roadmap& roadmap, std::uint64_t key);
/// @throws FormatError saying what is wrong with the bytes
Roadmap decode_roadmap(const std::string& bytes, std::uint64_t* key);

enum class CacheOutcome { kLoaded, kBuilt, kRebuiltStale, kRebuiltDamaged };
const char* to_string(CacheOutcome o);

struct CachedRoadmap {
  Roadmap roadmap;
  CacheOutcome outcome = CacheOutcome::kBuilt;
  double build_time_s = 0.0;  ///< wall clock building (0 when loaded)
  std::string cache_file;
};

/// Loads the roadmap for the cell file at `cell_path` from `cache_dir`/<cell name>.roadmap or
/// builds (and writes) it. Warnings (a damaged or unwritable cache) go to `diagnostics`.
/// @throws ConfigError for a bad cell file (load_cell) or a roadmap that cannot be built
CachedRoadmap load_or_build_roadmap(const std::string& cell_path, const std::string& cache_dir,
                                    const RoadmapOptions& options, Diagnostics& diagnostics);

}  // namespace harc::manipulator_planner
