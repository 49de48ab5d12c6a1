#include "harc/semantic_prior/prior_cache.hpp"

#include <harc/base/check.hpp>

#include <cstring>

namespace harc::semantic_prior {

namespace {

constexpr std::uint64_t kFnvOffset = 14695981039346656037ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

void mix(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
}

template <class T>
void mix_value(std::uint64_t& h, T v) {
  mix(h, &v, sizeof v);
}

}  // namespace

bool same_map_key(const SemanticMap& a, const SemanticMap& b) {
  return a.width == b.width && a.height == b.height && a.resolution == b.resolution &&
         a.origin.x == b.origin.x && a.origin.y == b.origin.y && a.origin.yaw == b.origin.yaw &&
         a.cells == b.cells;
}

std::uint64_t map_content_hash(const SemanticMap& map, int stride) {
  std::uint64_t h = kFnvOffset;
  mix_value(h, map.width);
  mix_value(h, map.height);
  mix_value(h, map.resolution);
  mix_value(h, map.origin.x);
  mix_value(h, map.origin.y);
  mix_value(h, map.origin.yaw);
  mix_value(h, stride);
  mix(h, map.cells.data(), map.cells.size());
  return h;
}

PriorCache::PriorCache(std::size_t capacity) : capacity_(capacity) {
  HARC_THROW_UNLESS(capacity >= 1, capacity);
}

std::list<PriorCache::Entry>::iterator PriorCache::locate(const SemanticMap& map, int stride,
                                                          std::uint64_t hash) {
  const auto [first, last] = index_.equal_range(hash);
  for (auto it = first; it != last; ++it) {
    if (it->second->stride == stride && same_map_key(it->second->map, map)) return it->second;
  }
  return lru_.end();
}

std::shared_ptr<const PriorMaps> PriorCache::find(const SemanticMap& map, int stride) {
  const auto entry = locate(map, stride, map_content_hash(map, stride));
  if (entry == lru_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, entry);
  return entry->priors;
}

void PriorCache::insert(const SemanticMap& map, int stride,
                        std::shared_ptr<const PriorMaps> priors) {
  const std::uint64_t hash = map_content_hash(map, stride);
  if (const auto entry = locate(map, stride, hash); entry != lru_.end()) {
    entry->priors = std::move(priors);
    lru_.splice(lru_.begin(), lru_, entry);
    return;
  }
  if (lru_.size() >= capacity_) {
    const auto victim = std::prev(lru_.end());
    const auto [first, last] = index_.equal_range(victim->hash);
    for (auto it = first; it != last; ++it) {
      if (it->second == victim) {
        index_.erase(it);
        break;
      }
    }
    lru_.erase(victim);
    ++evictions_;
  }
  lru_.push_front(Entry{hash, map, stride, std::move(priors)});
  index_.emplace(hash, lru_.begin());
}

}  // namespace harc::semantic_prior
