#pragma once
// The semantic_prior server's cache of whole-map predictions, keyed by map content: the
// class raster, the grid's geometry (size, resolution, origin) and the inference stride. A
// republished map (the same file again, a second subscriber's latched copy, a service request
// for the map on the topic) is answered without inference.
//
// Lookups hash the key (64-bit FNV-1a over the geometry and the cells) and then compare the
// stored key in full, so a hash collision is a miss, never someone else's priors. At most
// `capacity` entries; inserting into a full cache evicts the least recently used one.
// Not thread-safe (the component uses it from its executor only).
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <unordered_map>

#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

/// FNV-1a 64 over width, height, resolution, origin, `stride` and every cell.
std::uint64_t map_content_hash(const SemanticMap& map, int stride);
/// The cache's key comparison: the same geometry (size, resolution, origin) and cells.
bool same_map_key(const SemanticMap& a, const SemanticMap& b);

class PriorCache {
 public:
  /// @throws InvalidArgument for capacity 0.
  explicit PriorCache(std::size_t capacity);

  /// The priors cached for this map and stride (and marks them most recently used), or null.
  std::shared_ptr<const PriorMaps> find(const SemanticMap& map, int stride);
  /// Caches `priors` for the map and stride (replacing an entry of the same key), evicting
  /// the least recently used entry when full.
  void insert(const SemanticMap& map, int stride, std::shared_ptr<const PriorMaps> priors);

  std::size_t size() const { return lru_.size(); }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t evictions() const { return evictions_; }

 private:
  struct Entry {
    std::uint64_t hash = 0;
    SemanticMap map;
    int stride = 0;
    std::shared_ptr<const PriorMaps> priors;
  };
  std::list<Entry>::iterator locate(const SemanticMap& map, int stride, std::uint64_t hash);

  std::size_t capacity_;
  std::uint64_t evictions_ = 0;
  std::list<Entry> lru_;  ///< most recently used first
  std::unordered_multimap<std::uint64_t, std::list<Entry>::iterator> index_;
};

}  // namespace harc::semantic_prior
