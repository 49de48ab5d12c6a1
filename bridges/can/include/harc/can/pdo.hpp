#pragma once
// PDO mapping (CiA 301 §7.4.7): entries `index << 16 | sub << 8 | bits`, packed little-endian
// in mapping order; the SDO sequence that configures a PDO at start-up; pack / unpack.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harc/can/frame.hpp"
#include "harc/can/sdo_client.hpp"

namespace harc::can {

struct PdoEntry {
  uint16_t index = 0;
  uint8_t sub = 0;
  uint8_t bits = 0;  ///< 8, 16 or 32 (what the walker's objects use)
  bool is_signed = false;
  bool operator==(const PdoEntry& o) const {
    return index == o.index && sub == o.sub && bits == o.bits;
  }
};

struct PdoConfig {
  bool transmit = true;           ///< TPDO (device -> master) or RPDO (master -> device)
  int number = 1;                 ///< 1..4 (predefined connection set)
  uint32_t cob_id = 0;            ///< 0 = predefined (0x180/0x200 + 0x100 (n-1) + node)
  uint8_t transmission_type = 1;  ///< 1..240 synchronous, 254/255 event-driven
  uint16_t inhibit_100us = 0;
  uint16_t event_timer_ms = 0;
  std::vector<PdoEntry> entries;
};

inline uint32_t mapping_value(const PdoEntry& e) {
  return (static_cast<uint32_t>(e.index) << 16) | (static_cast<uint32_t>(e.sub) << 8) | e.bits;
}
std::size_t pdo_bits(const PdoConfig& p);
/// Effective COB-ID for `node` (the predefined one when cob_id == 0).
uint32_t pdo_cob_id(const PdoConfig& p, uint8_t node);
/// Communication / mapping object indices: 0x1400/0x1600 (RPDO), 0x1800/0x1A00 (TPDO) + n-1.
uint16_t pdo_comm_index(const PdoConfig& p);
uint16_t pdo_map_index(const PdoConfig& p);

/// The CiA 301 configuration sequence: invalidate the COB-ID (bit 31), transmission type,
/// inhibit / event timer (TPDO), mapping count 0, entries, count, valid COB-ID.
std::vector<SdoRequest> pdo_configuration(const PdoConfig& p, uint8_t node);
/// Writes COB-ID | 0x80000000 (marked optional: devices without that PDO abort).
SdoRequest pdo_disable(bool transmit, int number, uint8_t node);

/// Packs values (one per entry, low bits used) into a frame on the PDO's COB-ID.
CanFrame pdo_pack(const PdoConfig& p, uint8_t node, const std::vector<int64_t>& values);
/// Unpacks one value per entry (sign-extended where the entry is signed); nullopt when the
/// frame length is not the mapped length (a wrong DLC).
std::optional<std::vector<int64_t>> pdo_unpack(const PdoConfig& p, const CanFrame& f);

}  // namespace harc::can
