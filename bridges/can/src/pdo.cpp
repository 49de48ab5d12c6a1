#include "harc/can/pdo.hpp"

#include "harc/can/byte_io.hpp"
#include "harc/can/canopen.hpp"

namespace harc::can {

std::size_t pdo_bits(const PdoConfig& p) {
  std::size_t bits = 0;
  for (const auto& e : p.entries) bits += e.bits;
  return bits;
}

uint32_t pdo_cob_id(const PdoConfig& p, uint8_t node) {
  if (p.cob_id != 0) return p.cob_id;
  return p.transmit ? canopen::tpdo_id(p.number, node) : canopen::rpdo_id(p.number, node);
}

uint16_t pdo_comm_index(const PdoConfig& p) {
  return static_cast<uint16_t>((p.transmit ? 0x1800 : 0x1400) + p.number - 1);
}
uint16_t pdo_map_index(const PdoConfig& p) {
  return static_cast<uint16_t>((p.transmit ? 0x1A00 : 0x1600) + p.number - 1);
}

std::vector<SdoRequest> pdo_configuration(const PdoConfig& p, uint8_t node) {
  const std::string name = std::string(p.transmit ? "TPDO" : "RPDO") + std::to_string(p.number);
  const uint16_t comm = pdo_comm_index(p);
  const uint16_t map = pdo_map_index(p);
  const uint32_t cob = pdo_cob_id(p, node);
  std::vector<SdoRequest> seq;
  auto w = [&](uint16_t idx, uint8_t sub, uint32_t v, uint8_t size, const std::string& what) {
    seq.push_back(sdo_write(node, idx, sub, v, size, name + " " + what));
  };
  w(comm, 1, cob | 0x80000000u, 4, "COB-ID invalid");
  w(comm, 2, p.transmission_type, 1, "transmission type");
  if (p.transmit) {
    w(comm, 3, p.inhibit_100us, 2, "inhibit time");
    w(comm, 5, p.event_timer_ms, 2, "event timer");
  }
  w(map, 0, 0, 1, "mapping count 0");
  for (std::size_t i = 0; i < p.entries.size(); ++i) {
    w(map, static_cast<uint8_t>(i + 1), mapping_value(p.entries[i]), 4,
      "mapping entry " + std::to_string(i + 1));
  }
  w(map, 0, static_cast<uint32_t>(p.entries.size()), 1, "mapping count");
  w(comm, 1, cob, 4, "COB-ID valid");
  return seq;
}

SdoRequest pdo_disable(bool transmit, int number, uint8_t node) {
  PdoConfig p;
  p.transmit = transmit;
  p.number = number;
  SdoRequest r = sdo_write(
      node, pdo_comm_index(p), 1, pdo_cob_id(p, node) | 0x80000000u, 4,
      std::string(transmit ? "TPDO" : "RPDO") + std::to_string(number) + " disable unused");
  r.optional = true;
  return r;
}

CanFrame pdo_pack(const PdoConfig& p, uint8_t node, const std::vector<int64_t>& values) {
  CanFrame f;
  f.id = pdo_cob_id(p, node);
  f.len = static_cast<uint8_t>((pdo_bits(p) + 7) / 8);
  std::size_t bit = 0;
  for (std::size_t i = 0; i < p.entries.size(); ++i) {
    const uint32_t v = i < values.size() ? static_cast<uint32_t>(values[i]) : 0u;
    bytes::put_bits_le(f.data.data(), bit, p.entries[i].bits, v);
    bit += p.entries[i].bits;
  }
  return f;
}

std::optional<std::vector<int64_t>> pdo_unpack(const PdoConfig& p, const CanFrame& f) {
  if (f.rtr || f.len != (pdo_bits(p) + 7) / 8) return std::nullopt;
  std::vector<int64_t> out;
  std::size_t bit = 0;
  for (const auto& e : p.entries) {
    uint32_t raw = bytes::get_bits_le(f.data.data(), bit, e.bits);
    int64_t v = raw;
    if (e.is_signed && e.bits < 64 && (raw >> (e.bits - 1)) & 1u) {
      v = static_cast<int64_t>(raw) - (int64_t{1} << e.bits);
    }
    out.push_back(v);
    bit += e.bits;
  }
  return out;
}

}  // namespace harc::can
