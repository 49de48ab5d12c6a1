#pragma once
// External Control messages (the URCL way of streaming motion), PC side of the wire.
//
// Reverse interface (PC → robot, port 50001): 8 × int32 big-endian: word 0 = the robot's
// read timeout for the next message [ms]; words 1–6 = values × 1e6 (joint positions [rad]
// for servoj, velocities [rad/s] for speedj; in forward mode words 1–2 = trajectory action
// and point count); word 7 = control mode. Trajectory point (port 50003): 21 × int32:
// positions, velocities, accelerations (6 each, × 1e6), duration [s] × 1e6, blend radius
// [m] × 1e6 or spline type, motion type; the robot answers one int32 result. Script command
// (port 50004): 28 × int32, word 0 = command. Facts from ur-protocols.md.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace harc::ur::ec {

constexpr double kMult = 1e6;  ///< fixed-point scale of every External Control value
constexpr int kReverseWords = 8;
constexpr int kTrajectoryWords = 21;
constexpr int kScriptCommandWords = 28;

enum class ControlMode : int32_t {
  kStopped = -2,
  kUninitialised = -1,
  kIdle = 0,
  kServoj = 1,
  kSpeedj = 2,
  kForward = 3,
  kSpeedl = 4,
  kPose = 5,
  kFreedrive = 6,
  kToolInContact = 7,
  kTorque = 8,
};
enum class TrajectoryAction : int32_t {
  kCancel = -1,
  kNoop = 0,
  kStart = 1,
  kStreamStart = 2,
  kStreamEnd = 3
};
enum class TrajectoryResult : int32_t { kSuccess = 0, kCanceled = 1, kFailure = 2 };
/// Motion type word of a trajectory point; 51 = spline (then word 19 is the spline type).
enum class MotionType : int32_t { kMoveJ = 0, kMoveL = 1, kMoveP = 2, kMoveC = 3, kSpline = 51 };
enum class SplineType : int32_t { kCubic = 1, kQuintic = 2 };
enum class ScriptCommandType : int32_t {
  kZeroFtSensor = 0,
  kSetPayload = 1,
  kSetToolVoltage = 2,
  kStartForceMode = 3,
  kEndForceMode = 4,
  kStartToolContact = 5,
  kEndToolContact = 6,
};

/// Converts to fixed point; nullopt when not finite or outside int32 after scaling.
std::optional<int32_t> to_fixed(double value);
double from_fixed(int32_t value);

struct ReverseMessage {
  int32_t read_timeout_ms = 20;
  std::array<int32_t, 6> words{};  ///< already fixed-point (or action/count in forward mode)
  ControlMode mode = ControlMode::kIdle;
};
/// Servo / speed message from real values; nullopt when a value cannot be represented.
std::optional<ReverseMessage> make_joint_message(ControlMode mode,
                                                 const std::array<double, 6>& values,
                                                 int32_t read_timeout_ms);
ReverseMessage make_trajectory_control(TrajectoryAction action, int32_t point_count,
                                       int32_t read_timeout_ms);
ReverseMessage make_mode_message(ControlMode mode, int32_t read_timeout_ms);
std::array<uint8_t, 4 * kReverseWords> encode(const ReverseMessage& m);
/// Inverse of encode (tests, tools).
ReverseMessage decode_reverse(const uint8_t* bytes);

struct TrajectoryPoint {
  std::array<double, 6> positions{}, velocities{}, accelerations{};
  double duration = 0;  ///< [s] from the previous point
  double blend_radius = 0;
  MotionType motion = MotionType::kSpline;
  SplineType spline = SplineType::kCubic;  ///< used when motion == kSpline
};
/// nullopt when any value is not finite or not representable in fixed point.
std::optional<std::array<uint8_t, 4 * kTrajectoryWords>> encode(const TrajectoryPoint& p);

struct ScriptCommand {
  ScriptCommandType type = ScriptCommandType::kZeroFtSensor;
  std::array<int32_t, kScriptCommandWords - 1> args{};
};
ScriptCommand make_zero_ft_sensor();
/// @param mass [kg], @param cog centre of gravity [m] in the tool flange frame.
std::optional<ScriptCommand> make_set_payload(double mass, const std::array<double, 3>& cog);
ScriptCommand make_end_force_mode();
std::array<uint8_t, 4 * kScriptCommandWords> encode(const ScriptCommand& c);

}  // namespace harc::ur::ec
