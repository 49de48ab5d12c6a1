#pragma once
// Primary interface client (TCP 30001): reads the version message and robot messages that
// RTDE does not carry, and sends URScript (headless program start). Each read() parses at
// most one read budget (bytes and packets) and keeps at most kMaxPrimaryLinesPerRead texts
// and errors; the rest are counted.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "harc/ur/primary_codec.hpp"
#include "harc/ur/tcp.hpp"

namespace harc::ur {

constexpr size_t kMaxPrimaryLinesPerRead = 8;

struct PrimaryReadResult {
  std::optional<primary::VersionMessage> version;
  std::optional<primary::RobotModeData> mode;
  std::vector<std::string> texts;   ///< robot text messages (first kMaxPrimaryLinesPerRead)
  std::vector<std::string> errors;  ///< rejected packets (first kMaxPrimaryLinesPerRead)
  int texts_dropped = 0;            ///< texts beyond the first kMaxPrimaryLinesPerRead
  int rejected = 0;
  bool more = false;  ///< the budget ran out: call read() again without waiting
  int skipped = 0;    ///< well-framed packets of types not parsed here
  bool closed = false;
};

class PrimaryClient {
 public:
  explicit PrimaryClient(net::Connector connect = {}, net::ReadBudget budget = {})
      : connect_(std::move(connect)), budget_(budget) {}
  bool connect(const std::string& host, uint16_t port, std::chrono::milliseconds timeout,
               std::string* error, const std::atomic<bool>* cancel = nullptr);
  void disconnect();
  bool connected() const { return socket_.valid(); }
  int fd() const { return socket_.fd(); }
  PrimaryReadResult read();
  /// Sends a URScript program; a trailing newline is added when missing.
  bool send_script(std::string script, std::chrono::milliseconds timeout);
  /// Bytes held between reads (bounded by one packet plus one read chunk).
  size_t buffered() const { return buf_.size(); }

 private:
  void decode_one(const primary::Frame& f, PrimaryReadResult* out);

  net::Connector connect_;
  net::ReadBudget budget_;
  net::Socket socket_;
  std::vector<uint8_t> buf_;
};

}  // namespace harc::ur
