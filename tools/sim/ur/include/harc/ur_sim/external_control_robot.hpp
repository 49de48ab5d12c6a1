#pragma once
// The robot side of External Control, as the control program behaves on a controller
// (ur-protocols.md, "External Control"): fetch the program from the PC's script sender
// (`request_program\n`), open the sockets its socket_open(...) lines name, read one reverse
// message (8 × int32) per cycle with the timeout word 0 sets, and on a timeout, a closed
// socket or mode STOPPED stop the arm and halt. Forward mode reads the announced number of
// 21-word trajectory points and answers one int32 result on the trajectory socket.
#include <harc/base/time.hpp>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harc/ur/tcp.hpp"
#include "harc/ur_sim/ur5e_arm.hpp"

namespace harc::ur_sim {

namespace net = harc::ur::net;

struct ProgramEndpoints {
  std::string host;
  uint16_t reverse = 0, trajectory = 0, script_command = 0;
};
/// Finds socket_open("host", port, "reverse_socket" | "trajectory_socket" |
/// "script_command_socket") in a URScript program; nullopt without a reverse socket.
std::optional<ProgramEndpoints> parse_program(const std::string& script);

struct RobotProgramCounters {
  int64_t programs_fetched = 0;
  int64_t programs_started = 0;
  int64_t reverse_messages = 0;
  int64_t reverse_timeouts = 0;
  int64_t trajectories_done = 0;
  int64_t bad_messages = 0;  ///< unknown modes, bad trajectory points
  int64_t script_commands = 0;
};

class ExternalControlRobot {
 public:
  /// @param sender_host/sender_port where the URCap fetches the program; port 0 disables
  ///        fetching (programs then arrive over the primary interface only).
  ExternalControlRobot(std::string sender_host, uint16_t sender_port, Duration fetch_retry);

  /// Starts a program (from the script sender or the primary interface). Returns false and
  /// sets `*why` when it has no reverse socket_open or the connection fails.
  bool start_program(const std::string& script, Duration now, std::string* why);
  /// Stops the program and the arm (stopj).
  void halt(Ur5eArm* arm, const std::string& why);

  /// One controller cycle: fetch when idle, read reverse/trajectory/script sockets, command
  /// the arm, enforce the read timeout. Events worth a text message go to `*texts`.
  void step(Duration now, Ur5eArm* arm, std::vector<std::string>* texts);

  bool running() const { return running_; }
  int32_t control_mode() const { return mode_; }
  const RobotProgramCounters& counters() const { return counters_; }
  void fds(std::vector<int>* out) const;
  std::array<double, 3> payload_cog() const { return cog_; }
  double payload_mass() const { return mass_; }
  bool ft_zeroed() const { return ft_zeroed_; }

 private:
  void try_fetch(Duration now, std::vector<std::string>* texts);
  void handle_reverse(const int32_t* w, Ur5eArm* arm, std::vector<std::string>* texts);
  void finish_trajectory(int32_t result);

  std::string sender_host_;
  uint16_t sender_port_;
  Duration fetch_retry_;
  Duration next_fetch_{0};
  net::Socket fetch_;  // program request in progress (never blocks the cycle)
  std::vector<uint8_t> fetch_buf_;
  Duration fetch_deadline_{0};
  bool running_ = false;
  net::Socket reverse_, trajectory_, script_command_;
  std::vector<uint8_t> reverse_buf_, trajectory_buf_, script_buf_;
  Duration last_message_{0};
  Duration timeout_{std::chrono::seconds(1)};  // the program's first read waits 1 s
  int32_t mode_ = -1;
  int32_t points_expected_ = 0;
  std::vector<SimPoint> points_;
  bool trajectory_running_ = false;
  RobotProgramCounters counters_;
  std::array<double, 3> cog_{};
  double mass_ = 0;
  bool ft_zeroed_ = false;
};

}  // namespace harc::ur_sim
