#include "harc/walker_can_sim/canopen_slave.hpp"

#include "harc/can/byte_io.hpp"

namespace harc::walker_can_sim {

namespace bytes = can::bytes;

namespace {
// CiA 301 values, spelled out here (the simulator does not use the bridge's codec).
constexpr uint32_t kAbortCommand = 0x05040001, kAbortReadOnly = 0x06010002,
                   kAbortNoObject = 0x06020000, kAbortCannotMap = 0x06040041,
                   kAbortMapTooLong = 0x06040042, kAbortIncompatible = 0x06040043,
                   kAbortLength = 0x06070010, kAbortNoSub = 0x06090011,
                   kAbortDeviceState = 0x08000022;

CanFrame frame(uint32_t id, uint8_t len) {
  CanFrame f;
  f.id = id;
  f.len = len;
  return f;
}
}  // namespace

CanopenSlave::CanopenSlave(uint8_t node_id, std::string name)
    : node_id_(node_id), name_(std::move(name)) {}

void CanopenSlave::reset_communication() {
  od_ = ObjectDictionary{};
  od_.add(0x1000, 0, 4, 0, false);        // device type (profile sets it)
  od_.add(0x1001, 0, 1, 0, false, true);  // error register
  od_.add(0x1016, 0, 1, 1, false);
  od_.add(0x1016, 1, 4, 0, true);  // consumer: master id << 16 | time ms
  od_.add(0x1017, 0, 2, 0, true);  // producer heartbeat time, ms
  for (int n = 0; n < 4; ++n) {
    const uint16_t rc = static_cast<uint16_t>(0x1400 + n), rm = static_cast<uint16_t>(0x1600 + n);
    const uint16_t tc = static_cast<uint16_t>(0x1800 + n), tm = static_cast<uint16_t>(0x1A00 + n);
    // Every PDO starts invalid and unmapped: the master must configure what it uses.
    od_.add(rc, 0, 1, 2, false);
    od_.add(rc, 1, 4, 0x80000000u | (0x200u + 0x100u * n + node_id_), true);
    od_.add(rc, 2, 1, 255, true);
    od_.add(tc, 0, 1, 5, false);
    od_.add(tc, 1, 4, 0x80000000u | (0x180u + 0x100u * n + node_id_), true);
    od_.add(tc, 2, 1, 255, true);
    od_.add(tc, 3, 2, 0, true);
    od_.add(tc, 5, 2, 0, true);
    od_.add(rm, 0, 1, 0, true);
    od_.add(tm, 0, 1, 0, true);
    for (uint8_t s = 1; s <= 8; ++s) {
      od_.add(rm, s, 4, 0, true);
      od_.add(tm, s, 4, 0, true);
    }
    sync_count_[n] = 0;
    rpdo_pending_[n] = false;
  }
  master_heard_ = false;
  master_lost_ = false;
  add_profile_objects();
}

void CanopenSlave::power_on(Duration now, std::vector<CanFrame>& tx) {
  reset_communication();
  nmt_ = kPreOperational;
  CanFrame boot = frame(0x700u + node_id_, 1);
  boot.data[0] = kBootUp;
  tx.push_back(boot);
  next_heartbeat_ = now;
}

void CanopenSlave::send_emcy(uint16_t code, uint8_t error_register, std::vector<CanFrame>& tx) {
  od_.set(0x1001, 0, error_register);
  if (nmt_ == kStopped) return;
  CanFrame f = frame(0x080u + node_id_, 8);
  bytes::put_le16(f.data.data(), code);
  f.data[2] = error_register;
  tx.push_back(f);
}

uint32_t CanopenSlave::pdo_cob(bool transmit, int n) const {
  return static_cast<uint32_t>(
             od_.get(static_cast<uint16_t>((transmit ? 0x1800 : 0x1400) + n), 1)) &
         0x7FFu;
}
bool CanopenSlave::pdo_valid(bool transmit, int n) const {
  return (static_cast<uint32_t>(
              od_.get(static_cast<uint16_t>((transmit ? 0x1800 : 0x1400) + n), 1)) &
          0x80000000u) == 0;
}

void CanopenSlave::on_frame(const CanFrame& f, Duration now, std::vector<CanFrame>& tx) {
  if (f.extended || f.error || f.rtr) return;
  if (f.id == 0x000) return handle_nmt(f, now, tx);
  if (nmt_ == kStopped) return;  // only NMT (and heartbeat production) while stopped
  if (f.id == 0x080) {
    if (nmt_ != kOperational) return;
    for (int n = 0; n < 4; ++n) {
      if (rpdo_pending_[n]) {
        rpdo_pending_[n] = false;
        apply_rpdo(n, rpdo_latched_[n], now, tx);
      }
    }
    on_sync(now, tx);
    for (int n = 0; n < 4; ++n) {
      const uint8_t type = static_cast<uint8_t>(od_.get(static_cast<uint16_t>(0x1800 + n), 2));
      if (!pdo_valid(true, n) || type == 0 || type > 240) continue;
      if (++sync_count_[n] >= type) {
        sync_count_[n] = 0;
        send_tpdo(n, now, tx);
      }
    }
    return;
  }
  if (f.id == 0x600u + node_id_) return handle_sdo(f, now, tx);
  const auto consumer = static_cast<uint32_t>(od_.get(0x1016, 1));
  if (consumer != 0 && f.id == 0x700u + ((consumer >> 16) & 0x7F)) {
    last_master_heartbeat_ = now;
    master_heard_ = true;
    master_lost_ = false;
    return;
  }
  for (int n = 0; n < 4; ++n) {
    if (pdo_valid(false, n) && f.id == pdo_cob(false, n)) return handle_rpdo(n, f, now, tx);
  }
}

void CanopenSlave::handle_nmt(const CanFrame& f, Duration now, std::vector<CanFrame>& tx) {
  if (f.len != 2 || (f.data[1] != 0 && f.data[1] != node_id_)) return;
  switch (f.data[0]) {
    case 0x01: nmt_ = kOperational; break;
    case 0x02: nmt_ = kStopped; break;
    case 0x80: nmt_ = kPreOperational; break;
    case 0x81:
    case 0x82: power_on(now, tx); break;
    default: break;
  }
}

void CanopenSlave::handle_rpdo(int n, const CanFrame& f, Duration now, std::vector<CanFrame>& tx) {
  if (nmt_ != kOperational) return;
  const uint16_t map = static_cast<uint16_t>(0x1600 + n);
  std::size_t bits = 0;
  const int count = static_cast<int>(od_.get(map, 0));
  for (int s = 1; s <= count; ++s)
    bits += static_cast<uint32_t>(od_.get(map, static_cast<uint8_t>(s))) & 0xFF;
  if (f.len != (bits + 7) / 8) {
    ++pdo_length_errors_;
    send_emcy(0x8210, 0x11, tx);  // PDO not processed due to length error
    return;
  }
  const uint8_t type = static_cast<uint8_t>(od_.get(static_cast<uint16_t>(0x1400 + n), 2));
  if (type <= 240) {  // synchronous: act at the next SYNC
    rpdo_latched_[n] = f;
    rpdo_pending_[n] = true;
  } else {
    apply_rpdo(n, f, now, tx);
  }
}

void CanopenSlave::apply_rpdo(int n, const CanFrame& f, Duration now, std::vector<CanFrame>& tx) {
  const uint16_t map = static_cast<uint16_t>(0x1600 + n);
  const int count = static_cast<int>(od_.get(map, 0));
  std::size_t bit = 0;
  for (int s = 1; s <= count; ++s) {
    const uint32_t m = static_cast<uint32_t>(od_.get(map, static_cast<uint8_t>(s)));
    const uint16_t idx = static_cast<uint16_t>(m >> 16);
    const uint8_t sub = static_cast<uint8_t>(m >> 8);
    const uint8_t bits = static_cast<uint8_t>(m);
    if (od_.find(idx, sub)) {
      od_.set(idx, sub, bytes::get_bits_le(f.data.data(), bit, bits));
      on_write(idx, sub, now, tx);
    }
    bit += bits;
  }
}

void CanopenSlave::send_tpdo(int n, Duration now, std::vector<CanFrame>& tx) {
  before_tpdo(now);
  const uint16_t map = static_cast<uint16_t>(0x1A00 + n);
  const int count = static_cast<int>(od_.get(map, 0));
  CanFrame f = frame(pdo_cob(true, n), 0);
  std::size_t bit = 0;
  for (int s = 1; s <= count; ++s) {
    const uint32_t m = static_cast<uint32_t>(od_.get(map, static_cast<uint8_t>(s)));
    const uint8_t bits = static_cast<uint8_t>(m);
    const OdEntry* e = od_.find(static_cast<uint16_t>(m >> 16), static_cast<uint8_t>(m >> 8));
    bytes::put_bits_le(f.data.data(), bit, bits, e ? e->value : 0u);
    bit += bits;
  }
  f.len = static_cast<uint8_t>((bit + 7) / 8);
  tx.push_back(f);
}

uint32_t CanopenSlave::sdo_write_check(uint16_t index, uint8_t sub, uint32_t value,
                                       uint8_t size) const {
  const OdEntry* e = od_.find(index, sub);
  if (!e) return od_.has_index(index) ? kAbortNoSub : kAbortNoObject;
  if (!e->writable) return kAbortReadOnly;
  if (size != 0 && size != e->size) return kAbortLength;
  const bool rpdo_map = index >= 0x1600 && index <= 0x1603;
  const bool tpdo_map = index >= 0x1A00 && index <= 0x1A03;
  if (rpdo_map || tpdo_map) {
    const int n = index & 0x3;
    const bool transmit = tpdo_map;
    if (pdo_valid(transmit, n)) return kAbortDeviceState;  // COB-ID must be invalid first
    if (sub == 0) {
      std::size_t bits = 0;
      for (uint32_t s = 1; s <= value; ++s) {
        const OdEntry* m = od_.find(index, static_cast<uint8_t>(s));
        if (!m) return kAbortMapTooLong;
        const uint32_t mv = m->value;
        const OdEntry* obj =
            od_.find(static_cast<uint16_t>(mv >> 16), static_cast<uint8_t>(mv >> 8));
        if (!obj || !obj->mappable || (mv & 0xFF) != 8u * obj->size) return kAbortCannotMap;
        bits += mv & 0xFF;
      }
      if (bits > 64) return kAbortMapTooLong;
    } else if (od_.get(index, 0) != 0) {
      return kAbortIncompatible;  // entries change only while the count is 0
    }
  }
  return 0;
}

void CanopenSlave::handle_sdo(const CanFrame& f, Duration now, std::vector<CanFrame>& tx) {
  ++sdo_requests_;
  if (f.len != 8) return;  // not an SDO request; CiA 301 says ignore
  const uint8_t cmd = f.data[0];
  const uint16_t index = bytes::get_le16(&f.data[1]);
  const uint8_t sub = f.data[3];
  CanFrame r = frame(0x580u + node_id_, 8);
  bytes::put_le16(&r.data[1], index);
  r.data[3] = sub;
  auto abort_with = [&](uint32_t code) {
    r.data[0] = 0x80;
    bytes::put_le32(&r.data[4], code);
    tx.push_back(r);
  };
  const uint8_t ccs = cmd >> 5;
  if (cmd == 0x80) return;  // client abort: nothing in flight in an expedited server
  if (ccs == 1) {           // initiate download
    if (!(cmd & 0x02)) return abort_with(kAbortCommand);  // segmented: not offered
    const uint8_t size = (cmd & 0x01) ? static_cast<uint8_t>(4 - ((cmd >> 2) & 0x03)) : 0;
    uint32_t value = bytes::get_le32(&f.data[4]);
    if (size && size < 4) value &= (1u << (8 * size)) - 1u;
    if (const uint32_t code = sdo_write_check(index, sub, value, size)) return abort_with(code);
    od_.set(index, sub, value);
    on_write(index, sub, now, tx);
    r.data[0] = 0x60;
    tx.push_back(r);
    return;
  }
  if (ccs == 2) {  // initiate upload
    {
      const OdEntry* e = od_.find(index, sub);
      if (!e) return abort_with(od_.has_index(index) ? kAbortNoSub : kAbortNoObject);
      before_tpdo(now);
      e = od_.find(index, sub);
      r.data[0] = static_cast<uint8_t>(0x43 | ((4 - e->size) << 2));
      bytes::put_le32(&r.data[4], e->value);
      tx.push_back(r);
    }
    return;
  }
  abort_with(kAbortCommand);
}

void CanopenSlave::tick(Duration now, std::vector<CanFrame>& tx) {
  const auto producer = Duration(static_cast<int64_t>(od_.get(0x1017, 0)) * 1000000);
  if (producer.count() > 0 && now >= next_heartbeat_) {
    CanFrame hb = frame(0x700u + node_id_, 1);
    hb.data[0] = nmt_;
    tx.push_back(hb);
    next_heartbeat_ = now + producer;
  }
  const auto consumer = static_cast<uint32_t>(od_.get(0x1016, 1));
  const Duration consumer_time(static_cast<int64_t>(consumer & 0xFFFF) * 1000000);
  if (consumer_time.count() > 0 && master_heard_ && !master_lost_ &&
      now - last_master_heartbeat_ > consumer_time) {
    master_lost_ = true;
    send_emcy(0x8130, 0x11, tx);  // life guard / heartbeat error
    on_master_lost(now, tx);
  }
  if (nmt_ == kOperational) {
    for (int n = 0; n < 4; ++n) {
      const uint8_t type = static_cast<uint8_t>(od_.get(static_cast<uint16_t>(0x1800 + n), 2));
      const auto timer =
          Duration(static_cast<int64_t>(od_.get(static_cast<uint16_t>(0x1800 + n), 5)) * 1000000);
      if (!pdo_valid(true, n) || type < 254 || timer.count() == 0) continue;
      if (now >= next_event_[n]) {
        send_tpdo(n, now, tx);
        next_event_[n] = now + timer;
      }
    }
  }
}

}  // namespace harc::walker_can_sim
