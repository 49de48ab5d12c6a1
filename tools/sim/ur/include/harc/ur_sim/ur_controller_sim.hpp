#pragma once
// UrControllerSim: a loopback UR5e controller speaking RTDE, the primary/secondary
// interfaces and the robot side of External Control, stepped at 500 Hz (e-Series) by its own
// thread or by step() in tests. Timestamps come from a monotonic clock.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "harc/ur_sim/external_control_robot.hpp"
#include "harc/ur_sim/primary_server.hpp"
#include "harc/ur_sim/rtde_server.hpp"
#include "harc/ur_sim/ur5e_arm.hpp"

namespace harc::ur_sim {

struct SimConfig {
  std::string host = "127.0.0.1";
  uint16_t rtde_port = 30004;  ///< 0 = ephemeral (tests)
  uint16_t primary_port = 30001;
  uint16_t secondary_port = 30002;
  std::array<uint32_t, 4> version{5, 15, 0, 0};  ///< major ≥ 5: e-Series, 500 Hz
  int max_rtde_protocol = 2;                     ///< 1: an old controller refusing protocol 2
  Joints initial_q{0, -1.57, 1.57, -1.57, -1.57, 0};
  double speed_scaling = 1.0;
  /// Where the External Control URCap fetches its program; port 0 = never fetch.
  std::string script_sender_host = "127.0.0.1";
  uint16_t script_sender_port = 50002;
  Duration fetch_retry = std::chrono::milliseconds(500);
  bool remote_control = true;  ///< e-Series: scripts over primary only in remote control
  double boot_time_s = 60;     ///< controller `timestamp` at simulator start
};

/// A consistent copy of the simulator's state for tests and the component.
struct SimSnapshot {
  Joints q{}, qd{}, target_q{};
  double timestamp = 0;
  bool program_running = false;
  int32_t control_mode = -1;
  bool ft_zeroed = false;  ///< a zero-FT-sensor script command arrived
  int32_t safety_mode = 1;
  double speed_scaling = 1;
  RobotProgramCounters program;
  RtdeServerCounters rtde;
  size_t rtde_clients = 0;
  int64_t cycles = 0;
  int64_t overruns = 0;            ///< cycles started more than one period late
  std::vector<std::string> texts;  ///< text messages emitted so far (last 100)
};

class UrControllerSim {
 public:
  /// Binds every port. @throws harc::IoError when one is taken.
  explicit UrControllerSim(SimConfig config);
  ~UrControllerSim();
  UrControllerSim(const UrControllerSim&) = delete;
  UrControllerSim& operator=(const UrControllerSim&) = delete;

  /// Runs the controller cycle on a thread at the controller rate.
  void start();
  void stop();
  /// One controller cycle at monotonic time `now` (the thread calls this).
  void step(Duration now);

  uint16_t rtde_port() const { return rtde_.port(); }
  uint16_t primary_port() const { return primary_.primary_port(); }
  uint16_t secondary_port() const { return primary_.secondary_port(); }
  double cycle_hz() const { return cycle_hz_; }

  SimSnapshot snapshot() const;
  /// Fault injection: e.g. 3 = protective stop (the arm stops, the program keeps running).
  void set_safety_mode(int32_t mode);
  void set_speed_scaling(double s);
  void send_text(const std::string& text, uint8_t level = 3);

 private:
  void emit(const std::string& text, uint8_t level);

  SimConfig config_;
  double cycle_hz_;
  mutable std::mutex mutex_;
  RtdeServer rtde_;
  PrimaryServer primary_;
  ExternalControlRobot robot_;
  Ur5eArm arm_;
  ControllerInputs inputs_;
  int32_t safety_mode_ = 1;
  double speed_scaling_;
  Duration start_{0};
  Duration last_step_{0};
  Duration last_primary_{0};
  int64_t cycles_ = 0, overruns_ = 0;
  int64_t cycle_index_ = -1;  // controller cycles since start (timestamp source)
  std::vector<std::string> texts_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace harc::ur_sim
