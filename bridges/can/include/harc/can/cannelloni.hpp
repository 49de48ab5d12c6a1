#pragma once
// cannelloni wire format (CAN over UDP / TCP), version 2 packets and the v1 TCP stream,
// written from the protocol description (docs in the cannelloni repository; see
// shared/reference/can-canopen.md). Everything is big-endian.
//
// UDP packet: u8 version (2), u8 opcode (0 DATA, 1 ACK, 2 NACK), u8 seq_no, u16 count, then
// `count` frames. Frame: u32 can_id (SocketCAN flags), u8 len (0x80 = FD), u8 flags (FD
// only), data (absent for RTR frames).
// TCP: both peers send "CANNELLONIv1" (no terminator), then frames back to back.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "harc/can/frame.hpp"

namespace harc::can::cannelloni {

inline constexpr uint8_t kVersion = 2;
inline constexpr uint8_t kOpData = 0, kOpAck = 1, kOpNack = 2;
inline constexpr uint8_t kFdLenFlag = 0x80;
inline constexpr std::size_t kHeaderSize = 5;
inline constexpr std::string_view kTcpHandshake = "CANNELLONIv1";

/// Bytes one frame takes on the wire.
std::size_t encoded_size(const CanFrame& f);

/// Appends one frame in the per-frame layout. @throws Error if validate(f) fails.
void append_frame(std::vector<uint8_t>& out, const CanFrame& f);

/// A DATA packet holding `n` frames. @throws Error if n > 65535 or a frame is invalid.
std::vector<uint8_t> encode_packet(uint8_t seq, const CanFrame* frames, std::size_t n,
                                   uint8_t opcode = kOpData);

enum class DecodeStatus {
  kOk,
  kTooShort,       ///< fewer than 5 header bytes
  kBadVersion,     ///< version byte is not 2
  kBadOpcode,      ///< opcode is not DATA/ACK/NACK
  kTruncated,      ///< count announces more frames than the bytes hold
  kInvalidFrame,   ///< a frame's length/flags are impossible (e.g. classic len 9)
  kTrailingBytes,  ///< bytes left after `count` frames
};
const char* to_string(DecodeStatus s);

/// Opcode of a packet that could not be decoded: neither DATA nor ACK/NACK, so a caller that
/// only looks at the opcode still takes nothing from it.
inline constexpr uint8_t kOpInvalid = 0xFF;

struct DecodedPacket {
  DecodeStatus status = DecodeStatus::kOk;
  uint8_t opcode = kOpInvalid;  ///< the header's opcode once status == kOk
  uint8_t seq = 0;
  std::vector<CanFrame> frames;  ///< all `count` frames, or none when status != kOk
  std::string error;             ///< human-readable reason when status != kOk
};

/// Decodes one UDP packet, whole or not at all: a malformed packet (status != kOk) yields
/// no frames and opcode kOpInvalid, whatever it held before the fault. Never throws.
DecodedPacket decode_packet(const uint8_t* data, std::size_t size);

/// Incremental decoder for the TCP stream (handshake, then frames split anywhere).
class StreamDecoder {
 public:
  /// Appends complete frames to `out`. Returns false once the stream is unusable (bad
  /// handshake or an impossible frame); error() says why and later calls return false.
  bool feed(const uint8_t* data, std::size_t n, std::vector<CanFrame>& out);
  bool handshake_done() const { return handshake_done_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  std::vector<uint8_t> buf_;
  bool handshake_done_ = false;
  std::string error_;
};

}  // namespace harc::can::cannelloni
