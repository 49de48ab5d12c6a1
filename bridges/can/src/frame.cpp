#include "harc/can/frame.hpp"

#include <cstdio>

namespace harc::can {

CanFrame CanFrame::make(uint32_t id, std::initializer_list<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(bytes.size() > 64 ? 64 : bytes.size());
  std::size_t i = 0;
  for (uint8_t b : bytes) {
    if (i >= f.data.size()) break;
    f.data[i++] = b;
  }
  return f;
}

CanFrame CanFrame::make_error(uint32_t cls, uint8_t ctrl, uint8_t tec, uint8_t rec) {
  CanFrame f;
  f.error = true;
  f.id = cls;
  f.len = 8;
  f.data[1] = ctrl;
  f.data[6] = tec;
  f.data[7] = rec;
  return f;
}

uint32_t CanFrame::raw_id() const {
  uint32_t raw = id & (extended || error ? kEffMask : kSffMask);
  if (extended) raw |= kEffFlag;
  if (rtr) raw |= kRtrFlag;
  if (error) raw |= kErrFlag;
  return raw;
}

void CanFrame::set_raw_id(uint32_t raw) {
  extended = (raw & kEffFlag) != 0;
  rtr = (raw & kRtrFlag) != 0;
  error = (raw & kErrFlag) != 0;
  id = raw & (extended || error ? kEffMask : kSffMask);
}

bool operator==(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.extended != b.extended || a.rtr != b.rtr || a.error != b.error ||
      a.fd != b.fd || a.fd_flags != b.fd_flags || a.len != b.len) {
    return false;
  }
  if (a.rtr) return true;
  for (std::size_t i = 0; i < a.len && i < a.data.size(); ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

bool is_fd_length(uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

std::optional<std::string> validate(const CanFrame& f) {
  char buf[96];
  if (f.extended && f.id > kEffMask) {
    std::snprintf(buf, sizeof buf, "extended id 0x%X exceeds 29 bits", f.id);
    return std::string(buf);
  }
  if (!f.extended && !f.error && f.id > kSffMask) {
    std::snprintf(buf, sizeof buf, "standard id 0x%X exceeds 11 bits", f.id);
    return std::string(buf);
  }
  if (f.fd) {
    if (!is_fd_length(f.len)) {
      std::snprintf(buf, sizeof buf, "CAN FD length %u is not a valid FD length", f.len);
      return std::string(buf);
    }
    if (f.rtr) return std::string("CAN FD has no remote frames");
    if (f.fd_flags & ~(kFdBrs | kFdEsi)) {
      std::snprintf(buf, sizeof buf, "unknown CAN FD flags 0x%02X", f.fd_flags);
      return std::string(buf);
    }
  } else {
    if (f.len > 8) {
      std::snprintf(buf, sizeof buf, "classic CAN length %u exceeds 8", f.len);
      return std::string(buf);
    }
    if (f.fd_flags != 0) return std::string("FD flags set on a classic frame");
  }
  return std::nullopt;
}

std::string to_string(const CanFrame& f) {
  char buf[8 + 3 + 2 + 128 + 1];
  int n = f.extended || f.error ? std::snprintf(buf, sizeof buf, "%08X", f.raw_id() & ~kEffFlag)
                                : std::snprintf(buf, sizeof buf, "%03X", f.id);
  std::string s(buf, static_cast<std::size_t>(n));
  if (f.fd) {
    std::snprintf(buf, sizeof buf, "##%X", f.fd_flags);
    s += buf;
  } else {
    s += '#';
  }
  if (f.rtr) {
    s += 'R';
    if (f.len) s += std::to_string(f.len);
    return s;
  }
  for (std::size_t i = 0; i < f.len && i < f.data.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    s += buf;
  }
  return s;
}

}  // namespace harc::can
