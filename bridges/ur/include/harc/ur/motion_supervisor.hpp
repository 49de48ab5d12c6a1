#pragma once
// The bridge's motion safety logic, free of sockets and clocks (time passed in).
//
// It decides, once per controller cycle, which External Control reverse message goes to the
// arm, and it validates every command before it can reach that message:
//  - servo setpoints and trajectories with a non-finite value, a joint outside its limits,
//    a wrong joint count, or an infeasible speed are rejected and counted;
//  - a servo stream that falls silent for longer than `command_timeout` stops the arm
//    (mode IDLE: the robot program stops the joints and holds);
//  - a (re)connected program or RTDE stream, an explicit stop(), and a stopping safety mode
//    (protective stop and worse) forget every command: nothing moves until a new command
//    arrives after that moment.
// Issue 5, "Safety and faults"; DESIGN.md, safety invariants.
#include <harc/base/error.hpp>
#include <harc/base/time.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "harc/ur/external_control.hpp"
#include "harc/ur/robot_state.hpp"

namespace harc::ur {

/// Joint position limits [rad] and speed limit [rad/s]; defaults are the UR5e's
/// (±360°, elbow ±180° as planners use it, 180°/s; ur-protocols.md).
struct JointLimits {
  std::array<double, 6> min_position{-2 * 3.141592653589793, -2 * 3.141592653589793,
                                     -3.141592653589793,     -2 * 3.141592653589793,
                                     -2 * 3.141592653589793, -2 * 3.141592653589793};
  std::array<double, 6> max_position{2 * 3.141592653589793, 2 * 3.141592653589793,
                                     3.141592653589793,     2 * 3.141592653589793,
                                     2 * 3.141592653589793, 2 * 3.141592653589793};
  double max_velocity = 3.141592653589793;
};

struct SupervisorConfig {
  Duration command_timeout = std::chrono::milliseconds(100);  ///< servo silence that stops the arm
  int32_t read_timeout_ms = 20;   ///< robot-side reverse read timeout, clamped to [2, 200]
  double max_servo_step = 0.5;    ///< largest |setpoint − actual q| accepted [rad]
  double speed_tolerance = 1.05;  ///< trajectory segment speed may reach limit × this
  JointLimits limits;
};

enum class CommandStatus {
  kAccepted,
  kNotFinite,    ///< NaN or infinity somewhere
  kWrongSize,    ///< not 6 joints
  kOutOfLimits,  ///< a joint position outside its limits, or a velocity above the limit
  kTooFar,       ///< servo setpoint too far from the actual position
  kInfeasible,   ///< trajectory times not increasing or segment faster than the limit
  kNotReady,     ///< no robot state yet, or no control program connected
  kBusy,         ///< servo setpoint while a trajectory runs (stop it first)
  kSafetyStop,   ///< the robot is in a stopping safety mode
};
const char* to_string(CommandStatus s);

/// One trajectory waypoint as the planner sends it.
struct Waypoint {
  std::vector<double> positions;   ///< 6 joints [rad]
  std::vector<double> velocities;  ///< empty, or 6 joints [rad/s]
  double time_from_start = 0;      ///< [s], strictly increasing, first > 0
};

enum class MotionMode { kIdle, kServo, kTrajectory };
const char* to_string(MotionMode m);

struct SupervisorCounters {
  int64_t rejected_commands = 0;
  int64_t command_timeouts = 0;
  int64_t safety_stops = 0;
  int64_t trajectories_started = 0;
  int64_t trajectories_finished = 0;
};

class MotionSupervisor {
 public:
  /// @throws harc::InvalidArgument for a non-positive command_timeout or inverted limits.
  explicit MotionSupervisor(SupervisorConfig config);

  /// Latest robot state (actual q for the servo step check, safety mode for stops).
  void on_state(const RobotState& s, Duration now);
  /// The control program connected its reverse socket (fresh start or reconnect).
  /// @return trajectories that were running on the old program (now aborted, never to
  ///         report a result).
  int on_program_connected(Duration now);
  int on_program_disconnected(Duration now);
  /// The RTDE stream (re)started: stale commands are forgotten too.
  void on_stream_restarted(Duration now);
  void on_trajectory_result(ec::TrajectoryResult r, Duration now);

  CommandStatus servo(const std::vector<double>& q, Duration now);
  /// Validates against the latest actual q (first segment included) and replaces any running
  /// trajectory (the old one is cancelled first).
  CommandStatus trajectory(const std::vector<Waypoint>& points, Duration now);
  /// Cancels any motion; the arm stops and holds until a new command.
  void stop(Duration now);

  struct Output {
    ec::ReverseMessage reverse;
    std::vector<ec::TrajectoryPoint> points;  ///< to write on the trajectory socket now
    bool command_timed_out = false;           ///< this tick stopped a silent servo stream
  };
  /// The message for this controller cycle. Call once per received state while a program
  /// is connected.
  Output tick(Duration now);

  MotionMode mode() const { return mode_; }
  bool program_connected() const { return program_connected_; }
  const SupervisorCounters& counters() const { return counters_; }
  const SupervisorConfig& config() const { return config_; }

 private:
  CommandStatus reject(CommandStatus s);
  void forget_commands();

  SupervisorConfig config_;
  SupervisorCounters counters_;
  MotionMode mode_ = MotionMode::kIdle;
  bool program_connected_ = false;
  std::optional<RobotState> state_;
  std::array<double, 6> servo_target_{};
  Duration last_servo_{0};
  std::vector<ec::TrajectoryPoint> pending_points_;  ///< trajectory waiting to be started
  bool cancel_pending_ = false;
  int trajectories_in_flight_ = 0;
};

}  // namespace harc::ur
