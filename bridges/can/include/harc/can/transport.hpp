#pragma once
// One interface for every way harc reaches a CAN bus: SocketCAN, cannelloni over UDP
// (point to point, or the user-space bus of several local nodes) and cannelloni over TCP.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "harc/can/frame.hpp"

namespace harc::can {

enum class SendResult {
  kSent,
  kQueueFull,     ///< the TX queue stayed full (ENOBUFS) after the bounded retries
  kNotConnected,  ///< stream transport without a peer right now; frame dropped
  kInvalid,       ///< validate(frame) failed, or FD on a classic-only link
  kError,         ///< any other I/O error (counted; errno text in last_error())
};
const char* to_string(SendResult r);

/// Counters every transport keeps; read them at any time from any thread.
struct TransportStats {
  uint64_t tx_frames = 0;
  uint64_t rx_frames = 0;
  uint64_t tx_failed = 0;         ///< send() != kSent
  uint64_t tx_retries = 0;        ///< ENOBUFS retries that were needed
  uint64_t rx_malformed = 0;      ///< packets / frames rejected by the decoder
  uint64_t rx_sequence_gaps = 0;  ///< cannelloni seq_no jumps (lost packets)
  uint64_t reconnects = 0;        ///< stream transports: new peer connections
  uint64_t rx_foreign = 0;        ///< datagrams / connections from a source not configured
};

/// Bounds on what one receive() call takes from the socket; what is left stays in the
/// kernel's (bounded) socket buffer for the next call.
inline constexpr std::size_t kMaxRxFramesPerCall = 1024;    ///< stops after the datagram that
                                                            ///< reaches it
inline constexpr std::size_t kMaxRxBytesPerCall = 1 << 20;  ///< datagram / stream bytes

/// A CAN bus endpoint. send() and receive() may run concurrently on two threads (one
/// each); neither blocks longer than its timeout. Error frames (bus-off, passive, warning,
/// restarted) are delivered by receive() like any other frame, with `error` set.
class CanTransport {
 public:
  virtual ~CanTransport() = default;
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  /// Queues one frame on the bus without blocking (beyond bounded ENOBUFS retries).
  virtual SendResult send(const CanFrame& f) = 0;
  /// Appends frames that arrive within `timeout` (returns as soon as one batch is read;
  /// timeout 0 = only what is already there). Returns the number appended.
  virtual std::size_t receive(std::vector<CanFrame>& out, std::chrono::milliseconds timeout) = 0;
  /// Human-readable endpoint, e.g. "udp-bus 127.0.0.1:20000 slot 1/8".
  virtual std::string describe() const = 0;
  /// True where the link carries CAN FD frames.
  virtual bool fd_capable() const = 0;

  TransportStats stats() const;
  std::string last_error() const;

 protected:
  struct Counters {
    std::atomic<uint64_t> tx_frames{0}, rx_frames{0}, tx_failed{0}, tx_retries{0}, rx_malformed{0},
        rx_sequence_gaps{0}, reconnects{0}, rx_foreign{0};
  };
  Counters counters_;
  void set_last_error(std::string e);

 private:
  mutable std::mutex error_mutex_;
  std::string last_error_;
};

/// Where a transport points. URI forms (parse_transport_uri); addresses are numeric IPv4
/// (or `localhost`):
///   socketcan:<ifname>[?filter=<id:mask,...>&fd=0|1]   e.g. socketcan:can0
///   udp-bus:<address>:<base_port>[/<slots>]              e.g. udp-bus:127.0.0.1:20000/8
///   udp:[<bind_address>:]<bind_port>@<host>:<port>       point-to-point cannelloni; binds
///        127.0.0.1 unless told (a non-loopback peer needs the bind address named)
///   tcp-client:<host>:<port>
///   tcp-server:<address>:<port>[?peer=<address>]         peer defaults to 127.0.0.1 on a
///        loopback listen address and must be named on any other
/// Trust: a tunnel (every kind but socketcan) only takes traffic from its configured peers
/// (udp: host:port, udp-bus: the other slots of the range, tcp-client: the server it dials,
/// tcp-server: connections from `peer`); the rest is dropped and counted (rx_foreign).
struct TransportConfig {
  enum class Kind { kSocketCan, kUdpBus, kUdp, kTcpClient, kTcpServer } kind = Kind::kUdpBus;
  std::string interface = "can0";          ///< socketcan
  std::string address = "127.0.0.1";       ///< bind address (udp-bus, tcp-server) or peer host
  uint16_t port = 20000;                   ///< bus base port, peer port or listen port
  std::string bind_address = "127.0.0.1";  ///< udp: local address
  uint16_t bind_port = 0;                  ///< udp: local port (0 = any)
  std::string peer = "127.0.0.1";          ///< tcp-server: the one address accepted
  int slots = 8;                           ///< udp-bus: number of ports in the bus range
  std::string filters;                     ///< socketcan: "id:mask,id~mask,#errmask"
  bool fd = true;                          ///< socketcan: use FD frames where the link offers them

  /// Error frames come from the local controller itself (SocketCAN), not through a tunnel
  /// where they describe a remote controller, or a forger, and no restart may ever follow.
  bool local_controller() const { return kind == Kind::kSocketCan; }
};

/// @throws TransportError naming the URI and what is wrong with it.
TransportConfig parse_transport_uri(const std::string& uri);

/// Opens the transport. @throws TransportError (socket, bind, interface missing).
std::unique_ptr<CanTransport> open_transport(const TransportConfig& cfg);

}  // namespace harc::can
