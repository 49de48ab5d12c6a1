#pragma once
// CANopen CiA 301 services the walker master needs, as frame codecs: NMT, SYNC, heartbeat,
// EMCY, expedited SDO (see shared/reference/can-canopen.md for the tables). Data bytes are
// little-endian. Decoders never throw: a malformed frame is a value saying so.
#include <harc/base/time.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "harc/can/frame.hpp"

namespace harc::can::canopen {

enum class NmtCommand : uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
/// Heartbeat states; kUnknown (0xFF) = never heard / lost.
enum class NmtState : uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
  kUnknown = 0xFF,
};
const char* to_string(NmtState s);

inline constexpr uint32_t kNmtId = 0x000, kSyncId = 0x080;
inline constexpr uint32_t emcy_id(uint8_t node) { return 0x080u + node; }
inline constexpr uint32_t tpdo_id(int n, uint8_t node) { return 0x180u + 0x100u * (n - 1) + node; }
inline constexpr uint32_t rpdo_id(int n, uint8_t node) { return 0x200u + 0x100u * (n - 1) + node; }
inline constexpr uint32_t sdo_response_id(uint8_t node) { return 0x580u + node; }
inline constexpr uint32_t sdo_request_id(uint8_t node) { return 0x600u + node; }
inline constexpr uint32_t heartbeat_id(uint8_t node) { return 0x700u + node; }

/// What a standard COB-ID is in the predefined connection set.
enum class Function {
  kNmt,
  kSync,
  kEmcy,
  kTpdo,
  kRpdo,
  kSdoResponse,
  kSdoRequest,
  kHeartbeat,
  kUnknown
};
struct CobId {
  Function function = Function::kUnknown;
  uint8_t node = 0;  ///< 1..127 (0 for NMT and SYNC)
  int pdo = 0;       ///< 1..4 for PDOs
};
CobId classify(const CanFrame& f);

CanFrame nmt(NmtCommand cs, uint8_t node);  ///< node 0 = all nodes
CanFrame sync(std::optional<uint8_t> counter = std::nullopt);
CanFrame heartbeat(uint8_t node, NmtState s);
/// State byte of a heartbeat frame; nullopt unless len == 1 and the state is known.
std::optional<NmtState> decode_heartbeat(const CanFrame& f);

struct Emcy {
  uint16_t code = 0;           ///< 0x0000 = error reset / no error
  uint8_t error_register = 0;  ///< object 0x1001
  std::array<uint8_t, 5> manufacturer{};
};
/// nullopt unless the frame has the 8 bytes an EMCY carries.
std::optional<Emcy> decode_emcy(const CanFrame& f);
/// Error class text from the upper byte(s) of the code (CiA 301 table 21).
std::string describe_emcy(uint16_t code);

// --- SDO, expedited only (at most 4 data bytes) ---
/// Download (write) request: command 0x2F/0x2B/0x27/0x23 for 1/2/3/4 bytes.
/// @throws Error if size is not 1..4.
CanFrame sdo_download(uint8_t node, uint16_t index, uint8_t sub, uint32_t value, uint8_t size);
/// Upload (read) request: command 0x40.
CanFrame sdo_upload(uint8_t node, uint16_t index, uint8_t sub);
/// Abort transfer (0x80), either direction.
CanFrame sdo_abort(uint32_t cob_id, uint16_t index, uint8_t sub, uint32_t code);

struct SdoResponse {
  enum class Kind { kDownloadDone, kUploadData, kAbort, kMalformed } kind = Kind::kMalformed;
  uint16_t index = 0;
  uint8_t sub = 0;
  uint32_t value = 0;  ///< upload data (zero-extended), or the abort code
  uint8_t size = 0;    ///< upload: bytes indicated (4 when the server did not say)
  std::string error;   ///< kMalformed: why
};
/// Decodes a server response (COB-ID 0x580 + node). Segmented responses are kMalformed.
SdoResponse decode_sdo_response(const CanFrame& f);

namespace abort {
inline constexpr uint32_t kToggle = 0x05030000, kTimeout = 0x05040000, kCommand = 0x05040001,
                          kUnsupportedAccess = 0x06010000, kWriteOnly = 0x06010001,
                          kReadOnly = 0x06010002, kNoObject = 0x06020000, kCannotMap = 0x06040041,
                          kMapTooLong = 0x06040042, kLengthMismatch = 0x06070010,
                          kNoSubindex = 0x06090011, kValueRange = 0x06090030, kGeneral = 0x08000000,
                          kDeviceState = 0x08000022;
}
/// CiA 301 text for an SDO abort code ("object does not exist", ...).
std::string describe_abort(uint32_t code);

}  // namespace harc::can::canopen
