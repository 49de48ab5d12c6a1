#pragma once
// The servers the bridge runs for External Control: the script sender (robot asks
// "request_program\n", gets the URScript program) and the robot's three data connections
// (reverse, trajectory, script command), each holding the latest connection the robot made.
// Bounded against anything else on the network: the robot links accept connections only from
// the robot's address and read at most `max_read` bytes per poll; the script sender holds at
// most `max_clients` connections (the oldest goes when a new one arrives) and closes clients
// idle longer than `idle_timeout`. Refused and closed connections are counted.
#include <harc/base/time.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harc/ur/tcp.hpp"

namespace harc::ur {

/// Connections accepted per poll; more wait in the listen backlog (bounded by the kernel).
constexpr int kMaxAcceptsPerPoll = 16;

struct ScriptSenderLimits {
  size_t max_clients = 8;
  Duration idle_timeout = std::chrono::seconds(2);
};

/// Answers `request_program\n` with the program, then closes that connection.
class ScriptSender {
 public:
  /// @throws harc::IoError when the port cannot be bound.
  ScriptSender(const std::string& bind_host, uint16_t port, ScriptSenderLimits limits = {});
  /// The program served from now on (it names ports known only after binding).
  void set_program(std::string program) { program_ = std::move(program); }
  struct Result {
    int served = 0;   ///< programs sent
    int dropped = 0;  ///< clients closed: idle, evicted for a newer one, or not a request
  };
  /// Accepts and serves pending requests.
  Result poll(Duration now);
  uint16_t port() const { return listener_.port(); }
  void fds(std::vector<int>* out) const;
  size_t clients() const { return clients_.size(); }

 private:
  struct Client {
    net::Socket socket;
    std::vector<uint8_t> buf;
    Duration since{0};
  };
  net::Listener listener_;
  ScriptSenderLimits limits_;
  std::string program_;
  std::vector<Client> clients_;  // oldest first
};

/// A listener keeping one robot connection; a new connection from the robot replaces the
/// old one (the robot reconnects after a program restart).
class RobotLink {
 public:
  /// `robot` (host byte order): the only peer address accepted; nullopt accepts any (tests).
  RobotLink(const std::string& bind_host, uint16_t port, std::optional<uint32_t> robot,
            size_t max_read = 4096);
  struct Event {
    bool connected = false;     ///< a new connection was accepted
    bool disconnected = false;  ///< the connection closed
    int refused = 0;            ///< connections from another address, closed at once
  };
  /// Accepts pending connections and reads what arrived into inbox() (at most max_read).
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
  std::optional<uint32_t> robot_;
  size_t max_read_;
  net::Socket socket_;
  std::vector<uint8_t> inbox_;
};

}  // namespace harc::ur
