#pragma once
// SocketCAN raw socket: classic frames, FD where the link's MTU offers it, id/mask filters,
// error frames (bus-off / passive / warning / restarted), kernel timestamps, non-blocking
// I/O, bounded retry on ENOBUFS. The frame conversion and filter parsing are plain
// functions so they are tested where the kernel has no AF_CAN.
#include <cstdint>
#include <string>
#include <vector>

#include "harc/can/transport.hpp"

namespace harc::can {

/// One CAN_RAW_FILTER entry: receive when (can_id & mask) == (id & mask), or the
/// opposite when `invert` (CAN_INV_FILTER). id and mask are raw (with EFF/RTR bits).
struct SocketCanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
  bool invert = false;
};

struct SocketCanFilterSet {
  std::vector<SocketCanFilter> filters;  ///< empty = receive everything
  uint32_t error_mask = 0x1FFFFFFFu;     ///< CAN_RAW_ERR_FILTER (classes to receive)
};

/// Parses ros2_socketcan-style filter text: comma-separated "id:mask" (match),
/// "id~mask" (inverted), "#errmask" (error classes); hex digits, optional 0x.
/// Empty text = all frames, all error classes. @throws TransportError on bad text.
SocketCanFilterSet parse_socketcan_filters(const std::string& text);

/// Raw SocketCAN frame image (struct can_frame = 16 bytes / canfd_frame = 72 bytes).
/// Returns the byte count to write (16 or 72). @pre validate(f) passes.
std::size_t to_socketcan(const CanFrame& f, uint8_t (&buf)[72]);
/// Parses what read() returned (16 = classic, 72 = FD). False for any other size or an
/// impossible length.
bool from_socketcan(const uint8_t* buf, std::size_t n, CanFrame& out);

class SocketCanTransport final : public CanTransport {
 public:
  /// Opens `ifname`. @throws TransportError when AF_CAN is missing (errno 97 on kernels
  /// without SocketCAN), the interface does not exist, or a socket option fails.
  SocketCanTransport(const std::string& ifname, const SocketCanFilterSet& filters, bool want_fd,
                     int enobufs_retries = 5);
  ~SocketCanTransport() override;

  SendResult send(const CanFrame& f) override;
  std::size_t receive(std::vector<CanFrame>& out, std::chrono::milliseconds timeout) override;
  std::string describe() const override;
  bool fd_capable() const override { return fd_; }

 private:
  int fd_sock_ = -1;
  bool fd_ = false;
  int enobufs_retries_;
  std::string ifname_;
};

}  // namespace harc::can
