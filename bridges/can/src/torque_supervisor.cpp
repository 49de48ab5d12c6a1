#include "harc/can/torque_supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace harc::can {

TorqueSupervisorConfig torque_supervisor_config(const DeviceConfig& cfg) {
  TorqueSupervisorConfig s;
  for (int d = 0; d < 2; ++d) {
    s.limits[d] = {cfg.drives[d].max_torque_nm, cfg.drives[d].reject_torque_nm,
                   cfg.drives[d].slew_nm_per_s};
  }
  s.watchdog = cfg.watchdog;
  return s;
}

bool DriveInputs::ready() const {
  return !bus_off && state[0] == DriveState::kOperationEnabled &&
         state[1] == DriveState::kOperationEnabled && configured[0] && configured[1];
}

bool DriveInputs::in_fault(int drive) const {
  return state[drive] == DriveState::kFault || state[drive] == DriveState::kFaultReactionActive;
}

TorqueSupervisor::TorqueSupervisor(const TorqueSupervisorConfig& cfg) : cfg_(cfg) {}

bool TorqueSupervisor::torque_active(const DriveInputs& drives) const {
  return enable_requested_ && !inhibited_ && armed_ && drives.ready();
}

void TorqueSupervisor::slew(Duration now) {
  const double dt = std::chrono::duration<double>(now - last_slew_).count();
  last_slew_ = now;
  for (int d = 0; d < 2; ++d) {
    const double step = cfg_.limits[d].slew_nm_per_s * std::max(dt, 0.0);
    applied_[d] += std::clamp(desired_[d] - applied_[d], -step, step);
  }
}

TorqueCommandResult TorqueSupervisor::command(const std::array<double, 2>& tau,
                                              const DriveInputs& drives, Duration now) {
  TorqueCommandResult r;
  if (!std::isfinite(tau[0]) || !std::isfinite(tau[1])) {
    r.verdict = TorqueVerdict::kRejectedNotFinite;
    return r;
  }
  for (int d = 0; d < 2; ++d) {
    if (std::fabs(tau[d]) > cfg_.limits[d].reject_nm) {
      r.verdict = TorqueVerdict::kRejectedRange;
      return r;
    }
  }
  for (int d = 0; d < 2; ++d) {
    const double m = cfg_.limits[d].max_nm;
    desired_[d] = std::clamp(tau[d], -m, m);
    r.clamped = r.clamped || desired_[d] != tau[d];
  }
  last_command_ = now;
  r.verdict = TorqueVerdict::kNotEnabled;
  if (!enable_requested_ || inhibited_) return r;
  if (!armed_) {
    armed_ = true;
    last_slew_ = now;
  }
  if (!torque_active(drives)) return r;
  slew(now);
  r.verdict = r.clamped ? TorqueVerdict::kClamped : TorqueVerdict::kApplied;
  return r;
}

bool TorqueSupervisor::command_stream_lost(Duration now) {
  if (!enable_requested_ || inhibited_) return false;
  last_command_ = now - cfg_.watchdog;  // the next watchdog check sees a stale stream
  armed_ = true;
  return true;
}

std::optional<EnableRefusal> TorqueSupervisor::check_enable(const DriveInputs& drives) const {
  for (int d = 0; d < 2; ++d) {
    if (!drives.configured[d]) return EnableRefusal{EnableRefusal::Reason::kNotConfigured, d};
    if (drives.in_fault(d)) return EnableRefusal{EnableRefusal::Reason::kFault, d};
  }
  if (drives.bus_off) return EnableRefusal{EnableRefusal::Reason::kBusOff, 0};
  return std::nullopt;
}

void TorqueSupervisor::enable(Duration now) {
  enable_requested_ = true;
  inhibited_ = false;
  armed_ = false;  // the watchdog arms with the first command after enable
  goal_ = {DriveGoal::kEnabled, DriveGoal::kEnabled};
  zero();
  last_command_ = now;
}

void TorqueSupervisor::disable() {
  enable_requested_ = false;
  armed_ = false;
  inhibited_ = false;
  goal_ = {DriveGoal::kDisabled, DriveGoal::kDisabled};
  zero();
}

bool TorqueSupervisor::trip() {
  const bool was = enable_requested_;
  enable_requested_ = false;
  armed_ = false;
  zero();
  for (DriveGoal& g : goal_) {
    if (g != DriveGoal::kFaultReset) g = DriveGoal::kDisabled;
  }
  return was;
}

void TorqueSupervisor::quick_stop() { goal_ = {DriveGoal::kQuickStop, DriveGoal::kQuickStop}; }

void TorqueSupervisor::inhibit() {
  inhibited_ = true;
  zero();
}

std::array<bool, 2> TorqueSupervisor::fault_reset(const DriveInputs& drives) {
  std::array<bool, 2> reset{};
  for (int d = 0; d < 2; ++d) {
    if (drives.in_fault(d)) {
      goal_[d] = DriveGoal::kFaultReset;
      reset[d] = true;
    }
  }
  return reset;
}

std::optional<Duration> TorqueSupervisor::watchdog_expired(Duration now) const {
  if (enable_requested_ && !inhibited_ && armed_ && now - last_command_ >= cfg_.watchdog)
    return now - last_command_;
  return std::nullopt;
}

std::optional<int> TorqueSupervisor::faulted_drive(const DriveInputs& drives) const {
  if (!enable_requested_) return std::nullopt;
  for (int d = 0; d < 2; ++d) {
    if (drives.in_fault(d)) return d;
  }
  return std::nullopt;
}

void TorqueSupervisor::settle_fault_resets(const DriveInputs& drives) {
  for (int d = 0; d < 2; ++d) {
    if (goal_[d] == DriveGoal::kFaultReset && !drives.in_fault(d)) goal_[d] = DriveGoal::kDisabled;
  }
}

void TorqueSupervisor::cycle(const DriveInputs& drives, Duration now) {
  if (torque_active(drives)) {
    slew(now);
  } else {
    applied_ = {0.0, 0.0};
    last_slew_ = now;
  }
}

}  // namespace harc::can
