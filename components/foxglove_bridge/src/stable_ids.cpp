#include "harc/foxglove_bridge/stable_ids.hpp"

namespace harc::foxglove {

StableIds::Change StableIds::update(const std::set<std::string>& current) {
  Change c;
  for (auto it = ids_.begin(); it != ids_.end();) {
    if (current.count(it->first) == 0) {
      c.removed.emplace_back(it->second, it->first);
      keys_.erase(it->second);
      it = ids_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& key : current) {
    if (ids_.count(key) != 0) continue;
    const uint32_t id = next_++;
    ids_.emplace(key, id);
    keys_.emplace(id, key);
    c.added.emplace_back(id, key);
  }
  return c;
}

uint32_t StableIds::id_of(const std::string& key) const {
  const auto it = ids_.find(key);
  return it == ids_.end() ? 0 : it->second;
}

const std::string* StableIds::key_of(uint32_t id) const {
  const auto it = keys_.find(id);
  return it == keys_.end() ? nullptr : &it->second;
}

}  // namespace harc::foxglove
