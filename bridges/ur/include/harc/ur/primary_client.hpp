#pragma once
// Primary interface client (TCP 30001): reads the version message and robot messages that
// RTDE does not carry, and sends URScript (headless program start).
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "harc/ur/primary_codec.hpp"
#include "harc/ur/tcp.hpp"

namespace harc::ur {

struct PrimaryReadResult {
  std::optional<primary::VersionMessage> version;
  std::optional<primary::RobotModeData> mode;
  std::vector<std::string> texts;   ///< robot text messages
  std::vector<std::string> errors;  ///< rejected packets
  int rejected = 0;
  int skipped = 0;  ///< well-framed packets of types not parsed here
  bool closed = false;
};

class PrimaryClient {
 public:
  bool connect(const std::string& host, uint16_t port, std::chrono::milliseconds timeout,
               std::string* error);
  void disconnect();
  bool connected() const { return socket_.valid(); }
  int fd() const { return socket_.fd(); }
  PrimaryReadResult read();
  /// Sends a URScript program; a trailing newline is added when missing.
  bool send_script(std::string script, std::chrono::milliseconds timeout);

 private:
  void decode_one(const primary::Frame& f, PrimaryReadResult* out);

  net::Socket socket_;
  std::vector<uint8_t> buf_;
};

}  // namespace harc::ur
