#pragma once
// The controller side of RTDE for the simulator, written from ur-protocols.md (not from the
// bridge's client): protocol versions 1 and 2 (others refused with accepted = 0), URControl
// version, output setup with the controller's type names and NOT_FOUND, frequencies above
// the controller maximum refused, input setup with one recipe id per accepted setup and
// IN_USE for inputs another client owns, start/pause, data packages at the requested rate
// driven by the controller cycle, text messages to clients.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "harc/ur/tcp.hpp"

namespace harc::ur_sim {

namespace net = harc::ur::net;

/// Everything a data package can carry, filled by the controller each cycle.
struct ControllerOutputs {
  double timestamp = 0;
  std::array<double, 6> actual_q{}, actual_qd{}, target_q{}, target_qd{}, actual_tcp_pose{},
      actual_tcp_force{}, actual_current{};
  int32_t robot_mode = 7, safety_mode = 1, safety_status = 1;
  uint32_t runtime_state = 1, robot_status_bits = 0, safety_status_bits = 1;
  double speed_scaling = 1, target_speed_fraction = 1;
  std::array<int32_t, 6> joint_mode{253, 253, 253, 253, 253, 253};
  uint64_t actual_digital_input_bits = 0;
  std::array<int32_t, 48> output_int_register{};
  std::array<double, 48> output_double_register{};
};

/// Inputs clients wrote (registers and the speed slider).
struct ControllerInputs {
  std::array<int32_t, 48> input_int_register{};
  std::array<double, 48> input_double_register{};
  uint32_t input_bit_registers0_to_31 = 0;
  uint32_t speed_slider_mask = 0;
  double speed_slider_fraction = 1;
};

struct RtdeServerCounters {
  int64_t clients_accepted = 0;
  int64_t packages_sent = 0;
  int64_t requests_rejected = 0;  ///< malformed, unknown, or refused requests
};

class RtdeServer {
 public:
  /// @param max_frequency 500 (e-Series) or 125 (CB3) Hz.
  /// @param cycle_hz controller cycle rate at which tick() is called.
  /// @param max_protocol 2, or 1 for an old controller that refuses protocol 2.
  RtdeServer(const std::string& host, uint16_t port, std::array<uint32_t, 4> version,
             double cycle_hz, int max_protocol = 2);
  ~RtdeServer();
  uint16_t port() const { return listener_.port(); }

  /// Accepts clients and answers their requests.
  void service(ControllerInputs* inputs);
  /// One controller cycle: sends data packages to started clients whose rate is due.
  void tick(const ControllerOutputs& out);
  /// Sends a text message to every client that negotiated a protocol version.
  void broadcast_text(const std::string& message, const std::string& source, uint8_t level);
  void fds(std::vector<int>* out) const;
  size_t client_count() const { return clients_.size(); }
  const RtdeServerCounters& counters() const { return counters_; }
  /// Messages clients sent to the controller (M packages), oldest first.
  const std::vector<std::string>& received_messages() const { return received_messages_; }

 private:
  struct Client;
  void handle(Client& c, uint8_t type, const uint8_t* p, size_t n, ControllerInputs* inputs);
  void release_inputs(const Client& c);

  net::Listener listener_;
  std::array<uint32_t, 4> version_;
  double cycle_hz_, max_frequency_;
  int max_protocol_;
  std::vector<std::unique_ptr<Client>> clients_;
  std::map<std::string, const Client*> input_owner_;
  uint8_t next_input_recipe_ = 1;
  RtdeServerCounters counters_;
  std::vector<std::string> received_messages_;
};

}  // namespace harc::ur_sim
