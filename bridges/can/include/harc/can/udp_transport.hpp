#pragma once
// cannelloni over UDP: point to point (a real cannelloni peer or a CAN-over-Ethernet
// gateway), and the user-space bus that lets several local nodes share frames.
//
// User-space bus: `slots` consecutive UDP ports from `base_port` on one address (default
// 127.0.0.1:20000, 8 slots). Each node binds the first free port of the range and sends
// every frame, one cannelloni packet per frame, to all other ports of the range, so any
// number of nodes up to `slots` — in one process or many — hear each other with no hub and
// no configuration. Like a real bus, a sender does not receive its own frames. Received
// frames carry the kernel's arrival time (SO_TIMESTAMPNS) on the steady clock.
//
// Only datagrams from a configured peer (point to point: the peer's address and port; on
// the bus: another slot of the range) are decoded; the rest are dropped and counted
// (rx_foreign), so a process elsewhere cannot inject frames, error frames or EMCY.
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "harc/can/transport.hpp"

namespace harc::can {

struct UdpEndpoint {
  std::string host;  ///< dotted IPv4 address
  uint16_t port = 0;
};

class UdpTransport final : public CanTransport {
 public:
  /// Binds `bind_address:bind_port` (0 = any free port), sends to every peer and receives
  /// only from them. @throws TransportError when an address is not numeric IPv4 or the
  /// socket cannot be created or bound.
  UdpTransport(const std::string& bind_address, uint16_t bind_port, std::vector<UdpEndpoint> peers);
  ~UdpTransport() override;

  /// Joins the user-space bus. @pre 1 <= slots <= 64.
  /// @throws TransportError when `address` is not numeric IPv4, or all `slots` ports are
  /// taken.
  static std::unique_ptr<UdpTransport> open_bus(const std::string& address, uint16_t base_port,
                                                int slots);

  SendResult send(const CanFrame& f) override;
  std::size_t receive(std::vector<CanFrame>& out, std::chrono::milliseconds timeout) override;
  std::string describe() const override;
  bool fd_capable() const override { return true; }

  uint16_t local_port() const { return local_port_; }

 private:
  int fd_ = -1;
  uint16_t local_port_ = 0;
  std::string bind_address_;
  std::vector<UdpEndpoint> peers_;
  /// Moves `from` to the front of send_order_ (first datagram from it). Holds tx_mutex_.
  void heard_from(const sockaddr_in& from);
  /// Points send_msgs_ at the peers in send_order_. Holds tx_mutex_ (or constructing).
  void address_send_msgs();
  /// Index into peers_ of the datagram's sender, or -1 for a foreign source.
  int peer_index(const sockaddr_in& from) const;
  /// Sets last_error at most once a second (a flood must not build a string per datagram).
  void note_rx_error(const std::string& what);

  std::vector<uint8_t> peer_addrs_;      // packed sockaddr_in, one per peer
  std::vector<std::size_t> send_order_;  // indices into peers_: heard-from peers first
  std::size_t live_peers_ = 0;           // how many of send_order_ we have heard from
  std::vector<mmsghdr>
      send_msgs_;     // one per peer, in send_order_; built once, guarded by tx_mutex_
  iovec send_iov_{};  // the packet being sent, shared by send_msgs_
  std::string description_;
  std::mutex tx_mutex_;
  uint8_t tx_seq_ = 0;
  std::vector<int> rx_seq_;       // per peer: last seq_no, -1 before the first datagram
  int64_t next_rx_error_ns_ = 0;  // receive thread only
};

}  // namespace harc::can
