#include "harc/can/canopen.hpp"

#include <cstdio>

#include "harc/can/byte_io.hpp"
#include "harc/can/error.hpp"

namespace harc::can::canopen {

const char* to_string(NmtState s) {
  switch (s) {
    case NmtState::kBootUp: return "boot-up";
    case NmtState::kStopped: return "stopped";
    case NmtState::kOperational: return "operational";
    case NmtState::kPreOperational: return "pre-operational";
    case NmtState::kUnknown: return "unknown";
  }
  return "?";
}

CobId classify(const CanFrame& f) {
  CobId c;
  if (f.extended || f.error || f.rtr) return c;
  const uint32_t id = f.id;
  if (id == kNmtId) {
    c.function = Function::kNmt;
    return c;
  }
  if (id == kSyncId) {
    c.function = Function::kSync;
    return c;
  }
  const uint32_t base = id & 0x780u;
  const uint8_t node = static_cast<uint8_t>(id & 0x7Fu);
  if (node == 0) return c;
  c.node = node;
  switch (base) {
    case 0x080: c.function = Function::kEmcy; break;
    case 0x180:
    case 0x280:
    case 0x380:
    case 0x480:
      c.function = Function::kTpdo;
      c.pdo = static_cast<int>((base - 0x180u) / 0x100u) + 1;
      break;
    case 0x200:
    case 0x300:
    case 0x400:
    case 0x500:
      c.function = Function::kRpdo;
      c.pdo = static_cast<int>((base - 0x200u) / 0x100u) + 1;
      break;
    case 0x580: c.function = Function::kSdoResponse; break;
    case 0x600: c.function = Function::kSdoRequest; break;
    case 0x700: c.function = Function::kHeartbeat; break;
    default: c.node = 0; break;
  }
  return c;
}

CanFrame nmt(NmtCommand cs, uint8_t node) {
  return CanFrame::make(kNmtId, {static_cast<uint8_t>(cs), node});
}

CanFrame sync(std::optional<uint8_t> counter) {
  return counter ? CanFrame::make(kSyncId, {*counter}) : CanFrame::make(kSyncId, {});
}

CanFrame heartbeat(uint8_t node, NmtState s) {
  return CanFrame::make(heartbeat_id(node), {static_cast<uint8_t>(s)});
}

std::optional<NmtState> decode_heartbeat(const CanFrame& f) {
  if (f.len != 1 || f.rtr) return std::nullopt;
  switch (f.data[0] & 0x7F) {  // bit 7 is the legacy node-guarding toggle
    case 0x00: return NmtState::kBootUp;
    case 0x04: return NmtState::kStopped;
    case 0x05: return NmtState::kOperational;
    case 0x7F: return NmtState::kPreOperational;
    default: return std::nullopt;
  }
}

std::optional<Emcy> decode_emcy(const CanFrame& f) {
  if (f.len != 8 || f.rtr) return std::nullopt;
  Emcy e;
  e.code = bytes::get_le16(f.data.data());
  e.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) e.manufacturer[i] = f.data[3 + i];
  return e;
}

std::string describe_emcy(uint16_t code) {
  if (code == 0x0000) return "error reset / no error";
  struct Entry {
    uint16_t code, mask;
    const char* text;
  };
  static const Entry table[] = {
      {0x8130, 0xFFFF, "life guard / heartbeat error"},
      {0x8110, 0xFFFF, "CAN overrun"},
      {0x8120, 0xFFFF, "CAN in error passive"},
      {0x8140, 0xFFFF, "recovered from bus-off"},
      {0x8210, 0xFFFF, "PDO not processed due to length error"},
      {0x1000, 0xFF00, "generic error"},
      {0x2000, 0xF000, "current"},
      {0x3000, 0xF000, "voltage"},
      {0x4000, 0xF000, "temperature"},
      {0x5000, 0xFF00, "device hardware"},
      {0x6000, 0xF000, "device software"},
      {0x7000, 0xFF00, "additional modules"},
      {0x8000, 0xF000, "monitoring / communication"},
      {0x9000, 0xFF00, "external error"},
      {0xF000, 0xFF00, "additional functions"},
      {0xFF00, 0xFF00, "device specific"},
  };
  for (const auto& e : table) {
    if ((code & e.mask) == e.code) {
      char buf[80];
      std::snprintf(buf, sizeof buf, "0x%04X %s", code, e.text);
      return buf;
    }
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "0x%04X", code);
  return buf;
}

CanFrame sdo_download(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
  if (size < 1 || size > 4)
    throw InvalidArgument("SDO expedited download carries 1..4 bytes, not " + std::to_string(size));
  CanFrame f = CanFrame::make(sdo_request_id(node), {0, 0, 0, 0, 0, 0, 0, 0});
  // ccs=1, n = 4 - size, e=1, s=1: 0x23 | (n << 2)
  f.data[0] = static_cast<uint8_t>(0x23 | ((4 - size) << 2));
  bytes::put_le16(&f.data[1], index);
  f.data[3] = sub;
  for (int i = 0; i < size; ++i) f.data[4 + i] = static_cast<uint8_t>(value >> (8 * i));
  return f;
}

CanFrame sdo_upload(uint8_t node, uint16_t index, uint8_t sub) {
  CanFrame f = CanFrame::make(sdo_request_id(node), {0x40, 0, 0, 0, 0, 0, 0, 0});
  bytes::put_le16(&f.data[1], index);
  f.data[3] = sub;
  return f;
}

CanFrame sdo_abort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t code) {
  CanFrame f = CanFrame::make(cob_id, {0x80, 0, 0, 0, 0, 0, 0, 0});
  bytes::put_le16(&f.data[1], index);
  f.data[3] = sub;
  bytes::put_le32(&f.data[4], code);
  return f;
}

SdoResponse decode_sdo_response(const CanFrame& f) {
  SdoResponse r;
  if (f.len != 8 || f.rtr) {
    r.error = "SDO response must have 8 bytes, got " + std::to_string(f.len);
    return r;
  }
  const uint8_t cmd = f.data[0];
  r.index = bytes::get_le16(&f.data[1]);
  r.sub = f.data[3];
  const uint32_t payload = bytes::get_le32(&f.data[4]);
  const uint8_t scs = cmd >> 5;
  if (cmd == 0x80) {
    r.kind = SdoResponse::Kind::kAbort;
    r.value = payload;
  } else if (scs == 3) {  // download response
    if (cmd != 0x60) {
      char buf[48];
      std::snprintf(buf, sizeof buf, "download response command 0x%02X", cmd);
      r.error = buf;
      return r;
    }
    r.kind = SdoResponse::Kind::kDownloadDone;
  } else if (scs == 2) {  // upload response
    const bool expedited = cmd & 0x02;
    const bool size_indicated = cmd & 0x01;
    if (!expedited) {
      r.error = "segmented SDO upload is not supported";
      return r;
    }
    r.kind = SdoResponse::Kind::kUploadData;
    r.size = size_indicated ? static_cast<uint8_t>(4 - ((cmd >> 2) & 0x03)) : 4;
    r.value = r.size == 4 ? payload : payload & ((1u << (8 * r.size)) - 1u);
  } else {
    r.error = "unexpected SDO server command specifier";
  }
  return r;
}

std::string describe_abort(uint32_t code) {
  switch (code) {
    case abort::kToggle: return "toggle bit not alternated";
    case abort::kTimeout: return "SDO protocol timed out";
    case abort::kCommand: return "command specifier not valid or unknown";
    case abort::kUnsupportedAccess: return "unsupported access to an object";
    case abort::kWriteOnly: return "attempt to read a write only object";
    case abort::kReadOnly: return "attempt to write a read only object";
    case abort::kNoObject: return "object does not exist in the object dictionary";
    case abort::kCannotMap: return "object cannot be mapped to the PDO";
    case abort::kMapTooLong: return "number and length of mapped objects exceed PDO length";
    case abort::kLengthMismatch:
      return "data type does not match, length of service parameter does not match";
    case abort::kNoSubindex: return "sub-index does not exist";
    case abort::kValueRange: return "invalid value for parameter";
    case abort::kGeneral: return "general error";
    case abort::kDeviceState:
      return "data cannot be transferred because of the present device state";
    default: break;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, "abort code 0x%08X", code);
  return buf;
}

}  // namespace harc::can::canopen
