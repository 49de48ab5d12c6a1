#pragma once
// The servers the bridge runs for External Control: the script sender (robot asks
// "request_program\n", gets the URScript program) and the robot's three data connections
// (reverse, trajectory, script command), each holding the latest connection the robot made.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "harc/ur/tcp.hpp"

namespace harc::ur {

/// Answers `request_program\n` with the program, then closes that connection.
class ScriptSender {
 public:
  /// @throws harc::IoError when the port cannot be bound.
  ScriptSender(const std::string& bind_host, uint16_t port);
  /// The program served from now on (it names ports known only after binding).
  void set_program(std::string program) { program_ = std::move(program); }
  /// Accepts and serves pending requests. @return number of programs sent.
  int poll();
  uint16_t port() const { return listener_.port(); }
  void fds(std::vector<int>* out) const;

 private:
  struct Client {
    net::Socket socket;
    std::vector<uint8_t> buf;
  };
  net::Listener listener_;
  std::string program_;
  std::vector<Client> clients_;
};

/// A listener keeping one robot connection; a new connection replaces the old one (the
/// robot reconnects after a program restart).
class RobotLink {
 public:
  RobotLink(const std::string& bind_host, uint16_t port);
  struct Event {
    bool connected = false;     ///< a new connection was accepted
    bool disconnected = false;  ///< the connection closed
  };
  /// Accepts a pending connection and reads what arrived into inbox().
  Event poll();
  bool connected() const { return socket_.valid(); }
  bool write(const uint8_t* data, size_t size, std::chrono::milliseconds timeout);
  std::vector<uint8_t>& inbox() { return inbox_; }
  uint16_t port() const { return listener_.port(); }
  void fds(std::vector<int>* out) const;
  void close() {
    socket_.close();
    inbox_.clear();
  }

 private:
  net::Listener listener_;
  net::Socket socket_;
  std::vector<uint8_t> inbox_;
};

}  // namespace harc::ur
