#pragma once
// Stable numeric ids for a changing set of names (channels: "topic|type"; services: "name|type"),
// as the protocol's advertise/unadvertise need: a name keeps its id while it exists, a new one
// gets the next id, and an id is never reused (a client may still hold a stale one).
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace harc::foxglove {

class StableIds {
 public:
  struct Change {
    std::vector<std::pair<uint32_t, std::string>> added;    ///< id, key; in key order
    std::vector<std::pair<uint32_t, std::string>> removed;  ///< id, key
  };
  /// Replaces the set with `current` and says what appeared and what vanished.
  Change update(const std::set<std::string>& current);
  /// The id of `key`, 0 when absent (ids start at 1).
  uint32_t id_of(const std::string& key) const;
  /// The key of `id`, nullptr when absent.
  const std::string* key_of(uint32_t id) const;

 private:
  uint32_t next_ = 1;
  std::map<std::string, uint32_t> ids_;
  std::map<uint32_t, std::string> keys_;
};

}  // namespace harc::foxglove
