#pragma once
// RTDE client: the connection sequence of ur-protocols.md (V 2 → 1, v, O, I…, S), then a
// non-blocking reader that turns data packages into RobotState values. Bounded against a
// hostile controller: the whole setup has one deadline and can be cancelled, and each read()
// parses at most `budget` (bytes and packages) before it returns.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "harc/ur/robot_state.hpp"
#include "harc/ur/rtde_codec.hpp"
#include "harc/ur/tcp.hpp"

namespace harc::ur {

struct RtdeClientConfig {
  std::string host = "127.0.0.1";
  uint16_t port = 30004;
  double frequency = 0;  ///< Hz; 0 = the controller's maximum (500 e-Series, 125 CB3)
  /// Input recipes to set up (each a list of input names); one refused recipe is logged and
  /// skipped so state streaming works on its own.
  std::vector<std::vector<std::string>> input_recipes;
  /// Connect timeout, and the deadline of the whole setup sequence after it.
  std::chrono::milliseconds timeout{1000};
  net::Connector connect;  ///< empty = net::connect_tcp
  /// Once set (process stopping), connect() gives up within ~20 ms.
  const std::atomic<bool>* cancel = nullptr;
  net::ReadBudget budget;
};

/// At most this many error lines per read() and text messages kept per setup; the rest
/// are counted.
constexpr size_t kMaxRtdeErrorsPerRead = 8;
constexpr size_t kMaxSetupMessages = 16;

/// What one read() found.
struct RtdeReadResult {
  std::vector<RobotState> states;
  std::vector<rtde::TextMessage> messages;
  std::vector<std::string> errors;  ///< first kMaxRtdeErrorsPerRead rejection reasons
  int rejected = 0;                 ///< packages rejected (unknown type, bad layout, NaN state)
  bool more = false;                ///< the budget ran out: call read() again without waiting
  bool closed = false;              ///< connection lost or reset (stream unrecoverable)
};

class RtdeClient {
 public:
  explicit RtdeClient(RtdeClientConfig config);

  /// Connects and runs the whole setup sequence; blocks up to 2 × timeout (less when
  /// cancelled).
  /// @return false with `*error` set (connection refused, versions refused, NOT_FOUND, type
  ///         mismatch, frequency above the maximum, start refused); the socket is closed then.
  bool connect(std::string* error);
  void disconnect();
  bool connected() const { return socket_.valid(); }
  int fd() const { return socket_.fd(); }

  /// Reads and decodes complete packages, within the read budget.
  RtdeReadResult read();
  /// Sends one data package for input recipe `index` (order of config.input_recipes, only
  /// those accepted). @return false if unknown index, wrong value types, or write failure.
  bool send_inputs(size_t index, const std::vector<rtde::Value>& values);

  int protocol_version() const { return protocol_; }
  const rtde::ControllerVersion& controller_version() const { return version_; }
  double frequency() const { return frequency_; }
  const rtde::Recipe& output_recipe() const { return output_; }
  const std::vector<rtde::Recipe>& input_recipes() const { return inputs_; }
  /// Text messages that arrived during connect() (the caller logs them), at most
  /// kMaxSetupMessages; `*dropped` receives how many more arrived.
  std::vector<rtde::TextMessage> take_setup_messages(int64_t* dropped);
  /// Bytes held between reads (bounded by one package plus one read chunk).
  size_t buffered() const { return buf_.size(); }

 private:
  bool request(const std::vector<uint8_t>& pkg, uint8_t reply_type, std::vector<uint8_t>* payload,
               std::string* error);
  void keep_setup_message(rtde::TextMessage m);
  void decode_one(const rtde::Frame& f, RtdeReadResult* out);

  RtdeClientConfig config_;
  net::Socket socket_;
  std::vector<uint8_t> buf_;
  int protocol_ = 2;
  rtde::ControllerVersion version_;
  double frequency_ = 0;
  rtde::Recipe output_;
  std::vector<rtde::Recipe> inputs_;
  std::vector<rtde::TextMessage> setup_messages_;
  int64_t setup_messages_dropped_ = 0;
  std::chrono::steady_clock::time_point setup_deadline_;
  std::vector<rtde::Value> scratch_;
};

}  // namespace harc::ur
