#pragma once
// A simulated device's object dictionary: (index, sub) -> value of 1, 2 or 4 bytes with an
// access right and whether a PDO may map it.
#include <cstdint>
#include <map>
#include <optional>
#include <utility>

namespace harc::walker_can_sim {

struct OdEntry {
  uint32_t value = 0;
  uint8_t size = 4;  ///< bytes: 1, 2 or 4
  bool writable = false;
  bool mappable = false;
  bool is_signed = false;
};

class ObjectDictionary {
 public:
  void add(uint16_t index, uint8_t sub, uint8_t size, uint32_t value, bool writable,
           bool mappable = false, bool is_signed = false);
  bool has_index(uint16_t index) const;
  OdEntry* find(uint16_t index, uint8_t sub);
  const OdEntry* find(uint16_t index, uint8_t sub) const;
  /// Value with sign extension for signed entries. @pre the entry exists.
  int64_t get(uint16_t index, uint8_t sub = 0) const;
  /// Sets the low `size` bytes, bypassing access rights (the device's own writes).
  void set(uint16_t index, uint8_t sub, int64_t value);

 private:
  std::map<std::pair<uint16_t, uint8_t>, OdEntry> entries_;
};

}  // namespace harc::walker_can_sim
