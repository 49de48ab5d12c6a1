#pragma once
// A CAN / CAN FD frame as values, independent of SocketCAN's structs (which only the
// SocketCAN transport touches). Flag and mask values are those of <linux/can.h>.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

namespace harc::can {

inline constexpr uint32_t kEffFlag = 0x80000000u;  ///< extended (29-bit) id, in a raw can_id
inline constexpr uint32_t kRtrFlag = 0x40000000u;  ///< remote transmission request
inline constexpr uint32_t kErrFlag = 0x20000000u;  ///< error frame (id holds the class)
inline constexpr uint32_t kSffMask = 0x000007FFu;
inline constexpr uint32_t kEffMask = 0x1FFFFFFFu;
inline constexpr uint8_t kFdBrs = 0x01;  ///< FD bit-rate switch
inline constexpr uint8_t kFdEsi = 0x02;  ///< FD error state indicator

/// Error-frame classes (can_id bits) and controller details (data[1]), linux/can/error.h.
namespace err {
inline constexpr uint32_t kTxTimeout = 0x001, kLostArb = 0x002, kCtrl = 0x004, kProt = 0x008,
                          kTrx = 0x010, kAck = 0x020, kBusOff = 0x040, kBusError = 0x080,
                          kRestarted = 0x100;
inline constexpr uint8_t kCtrlRxWarning = 0x04, kCtrlTxWarning = 0x08, kCtrlRxPassive = 0x10,
                         kCtrlTxPassive = 0x20, kCtrlActive = 0x40;
}  // namespace err

/// One frame. `id` excludes the flag bits; `len` is the payload length in bytes.
struct CanFrame {
  uint32_t id = 0;
  bool extended = false;
  bool rtr = false;
  bool error = false;    ///< error frame: `id` is the error class mask, data per error.h
  bool fd = false;       ///< CAN FD frame (len up to 64)
  uint8_t fd_flags = 0;  ///< kFdBrs | kFdEsi, FD only
  uint8_t len = 0;
  std::array<uint8_t, 64> data{};
  int64_t timestamp_ns = 0;  ///< reception, steady clock ns (kernel arrival stamp where the socket
                             ///< has one); 0 if unknown

  /// Classic 11-bit data frame. @pre id <= 0x7FF and bytes.size() <= 8 (checked by validate).
  static CanFrame make(uint32_t id, std::initializer_list<uint8_t> bytes);
  /// Error frame as SocketCAN delivers it: class bits `cls` (err::k*) in `id`, 8 data bytes,
  /// controller detail in data[1], TX / RX error counters in data[6] / data[7].
  static CanFrame make_error(uint32_t cls, uint8_t ctrl = 0, uint8_t tec = 0, uint8_t rec = 0);

  /// SocketCAN-style can_id with EFF/RTR/ERR flags.
  uint32_t raw_id() const;
  /// Inverse of raw_id(): sets id and the three flags.
  void set_raw_id(uint32_t raw);
};

bool operator==(const CanFrame& a, const CanFrame& b);  ///< ignores timestamp and unused data
inline bool operator!=(const CanFrame& a, const CanFrame& b) { return !(a == b); }

/// Why a frame is not a valid frame (id out of range, len > 8 classic / not an FD length,
/// FD flags on a classic frame, RTR on FD), or nullopt if valid.
std::optional<std::string> validate(const CanFrame& f);

/// True for the lengths a CAN FD frame can carry: 0..8, 12, 16, 20, 24, 32, 48, 64.
bool is_fd_length(uint8_t len);

/// candump-like text: "123#DEADBEEF", "12345678#..", "123#R", "123##1AABB".
std::string to_string(const CanFrame& f);

}  // namespace harc::can
