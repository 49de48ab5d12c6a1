#pragma once
// cannelloni over TCP (protocol v1): "CANNELLONIv1" both ways, then a stream of frames.
// The client reconnects on its own (at most every 200 ms); the server accepts one peer at
// a time, only from its configured peer address (others are closed at once and counted as
// rx_foreign), a new connection from it replacing the old one. One recv() of at most 4 KiB
// per receive() call.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include "harc/can/cannelloni.hpp"
#include "harc/can/transport.hpp"

namespace harc::can {

class TcpTransport final : public CanTransport {
 public:
  enum class Role { kClient, kServer };
  /// Client: connects to host:port (lazily, retried). Server: listens on host:port
  /// (port 0 = any; see local_port()) and accepts connections from `peer` only.
  /// @throws TransportError for a non-numeric address or if the server cannot listen.
  TcpTransport(Role role, std::string host, uint16_t port, const std::string& peer = "127.0.0.1");
  ~TcpTransport() override;

  SendResult send(const CanFrame& f) override;
  std::size_t receive(std::vector<CanFrame>& out, std::chrono::milliseconds timeout) override;
  std::string describe() const override;
  bool fd_capable() const override { return true; }

  bool connected() const;
  uint16_t local_port() const { return local_port_; }

 private:
  void close_connection_locked(std::string why);
  bool try_connect_locked();
  bool adopt_connection_locked(int fd);

  Role role_;
  std::string host_;
  uint16_t port_;
  uint16_t local_port_ = 0;
  uint32_t peer_addr_ = 0;  // server: network byte order
  int listen_fd_ = -1;
  int conn_fd_ = -1;
  mutable std::mutex mutex_;
  cannelloni::StreamDecoder decoder_;
  std::chrono::steady_clock::time_point next_connect_{};
};

}  // namespace harc::can
