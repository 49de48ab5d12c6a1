#include "harc/ur/motion_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace harc::ur {

const char* to_string(CommandStatus s) {
  switch (s) {
    case CommandStatus::kAccepted: return "accepted";
    case CommandStatus::kNotFinite: return "non-finite value";
    case CommandStatus::kWrongSize: return "wrong joint count";
    case CommandStatus::kOutOfLimits: return "joint limit exceeded";
    case CommandStatus::kTooFar: return "setpoint too far from actual position";
    case CommandStatus::kInfeasible: return "trajectory timing infeasible";
    case CommandStatus::kNotReady: return "no robot state or control program";
    case CommandStatus::kBusy: return "trajectory in progress";
    case CommandStatus::kSafetyStop: return "robot in a stopping safety mode";
  }
  return "?";
}

const char* to_string(MotionMode m) {
  switch (m) {
    case MotionMode::kIdle: return "idle";
    case MotionMode::kServo: return "servo";
    case MotionMode::kTrajectory: return "trajectory";
  }
  return "?";
}

MotionSupervisor::MotionSupervisor(SupervisorConfig config) : config_(config) {
  if (config_.command_timeout.count() <= 0)
    throw harc::InvalidArgument("command_timeout must be > 0");
  for (size_t j = 0; j < 6; ++j)
    if (!(config_.limits.min_position[j] < config_.limits.max_position[j]))
      throw harc::InvalidArgument("joint " + std::to_string(j) +
                                  ": min_position must be < max_position");
  if (!(config_.limits.max_velocity > 0)) throw harc::InvalidArgument("max_velocity must be > 0");
  config_.read_timeout_ms = std::clamp<int32_t>(config_.read_timeout_ms, 2, 200);
}

CommandStatus MotionSupervisor::reject(CommandStatus s) {
  ++counters_.rejected_commands;
  return s;
}

void MotionSupervisor::forget_commands() {
  if (mode_ == MotionMode::kTrajectory || !pending_points_.empty()) cancel_pending_ = true;
  pending_points_.clear();
  mode_ = MotionMode::kIdle;
}

void MotionSupervisor::on_state(const RobotState& s, Duration /*now*/) {
  const bool was_stopping = state_ && is_stopping_safety_mode(state_->safety_mode);
  state_ = s;
  if (is_stopping_safety_mode(s.safety_mode) && !was_stopping) {
    ++counters_.safety_stops;
    forget_commands();
  }
}

int MotionSupervisor::on_program_connected(Duration /*now*/) {
  program_connected_ = true;
  forget_commands();
  cancel_pending_ = false;  // a fresh program has no trajectory to cancel
  const int aborted = trajectories_in_flight_;
  trajectories_in_flight_ = 0;
  return aborted;
}

int MotionSupervisor::on_program_disconnected(Duration /*now*/) {
  program_connected_ = false;
  forget_commands();
  cancel_pending_ = false;
  const int aborted = trajectories_in_flight_;
  trajectories_in_flight_ = 0;
  return aborted;
}

void MotionSupervisor::on_stream_restarted(Duration /*now*/) {
  state_.reset();
  forget_commands();
}

void MotionSupervisor::on_trajectory_result(ec::TrajectoryResult /*r*/, Duration /*now*/) {
  if (trajectories_in_flight_ > 0) --trajectories_in_flight_;
  ++counters_.trajectories_finished;
  if (trajectories_in_flight_ == 0 && pending_points_.empty() && mode_ == MotionMode::kTrajectory)
    mode_ = MotionMode::kIdle;
}

CommandStatus MotionSupervisor::servo(const std::vector<double>& q, Duration now) {
  if (q.size() != 6) return reject(CommandStatus::kWrongSize);
  for (double v : q)
    if (!std::isfinite(v)) return reject(CommandStatus::kNotFinite);
  for (size_t j = 0; j < 6; ++j)
    if (q[j] < config_.limits.min_position[j] || q[j] > config_.limits.max_position[j])
      return reject(CommandStatus::kOutOfLimits);
  if (!state_ || !program_connected_) return reject(CommandStatus::kNotReady);
  if (is_stopping_safety_mode(state_->safety_mode)) return reject(CommandStatus::kSafetyStop);
  if (mode_ == MotionMode::kTrajectory) return reject(CommandStatus::kBusy);
  for (size_t j = 0; j < 6; ++j)
    if (std::abs(q[j] - state_->actual_q[j]) > config_.max_servo_step)
      return reject(CommandStatus::kTooFar);
  std::copy(q.begin(), q.end(), servo_target_.begin());
  last_servo_ = now;
  mode_ = MotionMode::kServo;
  return CommandStatus::kAccepted;
}

CommandStatus MotionSupervisor::trajectory(const std::vector<Waypoint>& points, Duration /*now*/) {
  if (points.empty()) return reject(CommandStatus::kWrongSize);
  const auto& lim = config_.limits;
  for (const auto& p : points) {
    if (p.positions.size() != 6 || (!p.velocities.empty() && p.velocities.size() != 6))
      return reject(CommandStatus::kWrongSize);
    if (!std::isfinite(p.time_from_start)) return reject(CommandStatus::kNotFinite);
    for (double v : p.positions)
      if (!std::isfinite(v)) return reject(CommandStatus::kNotFinite);
    for (double v : p.velocities)
      if (!std::isfinite(v)) return reject(CommandStatus::kNotFinite);
    for (size_t j = 0; j < 6; ++j) {
      if (p.positions[j] < lim.min_position[j] || p.positions[j] > lim.max_position[j])
        return reject(CommandStatus::kOutOfLimits);
      if (!p.velocities.empty() && std::abs(p.velocities[j]) > lim.max_velocity)
        return reject(CommandStatus::kOutOfLimits);
    }
  }
  if (!state_ || !program_connected_) return reject(CommandStatus::kNotReady);
  if (is_stopping_safety_mode(state_->safety_mode)) return reject(CommandStatus::kSafetyStop);

  std::vector<ec::TrajectoryPoint> out;
  out.reserve(points.size());
  std::array<double, 6> prev = state_->actual_q;
  double prev_t = 0;
  for (const auto& p : points) {
    const double dt = p.time_from_start - prev_t;
    if (!(dt > 0)) return reject(CommandStatus::kInfeasible);
    ec::TrajectoryPoint tp;
    for (size_t j = 0; j < 6; ++j) {
      if (std::abs(p.positions[j] - prev[j]) / dt > lim.max_velocity * config_.speed_tolerance)
        return reject(CommandStatus::kInfeasible);
      tp.positions[j] = p.positions[j];
      tp.velocities[j] = p.velocities.empty() ? 0.0 : p.velocities[j];
      prev[j] = p.positions[j];
    }
    tp.duration = dt;
    tp.motion = ec::MotionType::kSpline;
    tp.spline = ec::SplineType::kCubic;
    out.push_back(tp);
    prev_t = p.time_from_start;
  }
  if (mode_ == MotionMode::kTrajectory) cancel_pending_ = true;  // replace the running one
  pending_points_ = std::move(out);
  mode_ = MotionMode::kTrajectory;
  return CommandStatus::kAccepted;
}

void MotionSupervisor::stop(Duration /*now*/) { forget_commands(); }

MotionSupervisor::Output MotionSupervisor::tick(Duration now) {
  Output out;
  const int32_t timeout = config_.read_timeout_ms;
  if (cancel_pending_) {
    cancel_pending_ = false;
    out.reverse = ec::make_trajectory_control(ec::TrajectoryAction::kCancel, 0, timeout);
    return out;
  }
  switch (mode_) {
    case MotionMode::kServo:
      if (now - last_servo_ > config_.command_timeout) {
        ++counters_.command_timeouts;
        mode_ = MotionMode::kIdle;
        out.command_timed_out = true;
        out.reverse = ec::make_mode_message(ec::ControlMode::kIdle, timeout);
        return out;
      }
      // Finite and in range: checked on entry, so the fixed-point conversion cannot fail.
      out.reverse = *ec::make_joint_message(ec::ControlMode::kServoj, servo_target_, timeout);
      return out;
    case MotionMode::kTrajectory:
      if (!pending_points_.empty()) {
        out.reverse = ec::make_trajectory_control(
            ec::TrajectoryAction::kStart, static_cast<int32_t>(pending_points_.size()), timeout);
        out.points = std::move(pending_points_);
        pending_points_.clear();
        ++trajectories_in_flight_;
        ++counters_.trajectories_started;
      } else {
        out.reverse = ec::make_trajectory_control(ec::TrajectoryAction::kNoop, 0, timeout);
      }
      return out;
    case MotionMode::kIdle: break;
  }
  out.reverse = ec::make_mode_message(ec::ControlMode::kIdle, timeout);
  return out;
}

}  // namespace harc::ur
