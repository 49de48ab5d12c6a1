#include "harc/walker_can_sim/drive_sim.hpp"

#include <algorithm>
#include <cmath>

namespace harc::walker_can_sim {

using can::DriveState;

namespace {
constexpr uint16_t kRemote = 0x0200;   // statusword bit 9
constexpr uint16_t kVoltage = 0x0010;  // bit 4: voltage enabled
constexpr int8_t kCyclicSyncTorque = 10;
constexpr Duration kQuickStopSettle{50'000'000};  // options 1..3: disabled after the stop
}  // namespace

DriveSim::DriveSim(uint8_t node_id, std::string name, double rated_torque_nm, double counts_per_rad)
    : CanopenSlave(node_id, std::move(name)),
      rated_(rated_torque_nm),
      counts_per_rad_(counts_per_rad) {}

void DriveSim::add_profile_objects() {
  auto& o = od();
  o.set(0x1000, 0, 0x00020192);  // CiA 402 servo drive
  o.add(0x6040, 0, 2, 0, true, true);
  o.add(0x6041, 0, 2, 0, false, true);
  o.add(0x6060, 0, 1, 0, true, true, true);
  o.add(0x6061, 0, 1, 0, false, true, true);
  o.add(0x6071, 0, 2, 0, true, true, true);
  o.add(0x6077, 0, 2, 0, false, true, true);
  o.add(0x6064, 0, 4, 0, false, true, true);
  o.add(0x606C, 0, 4, 0, false, true, true);
  o.add(0x6076, 0, 4, static_cast<uint32_t>(std::lround(rated_ * 1000.0)), false);  // mN·m
  o.add(0x605A, 0, 2, 2, true, false, true);
  o.add(0x6007, 0, 2, 1, true, false, true);
  state_ = DriveState::kSwitchOnDisabled;  // not ready -> switch on disabled after self test
  fault_pending_ = false;
  last_cw_ = 0;
}

uint16_t DriveSim::statusword() const {
  switch (state_) {
    case DriveState::kNotReadyToSwitchOn: return kRemote;
    case DriveState::kSwitchOnDisabled: return kRemote | 0x0040;
    case DriveState::kReadyToSwitchOn: return kRemote | 0x0021;
    case DriveState::kSwitchedOn: return kRemote | kVoltage | 0x0023;
    case DriveState::kOperationEnabled: return kRemote | kVoltage | 0x0027;
    case DriveState::kQuickStopActive: return kRemote | kVoltage | 0x0007;
    case DriveState::kFaultReactionActive: return kRemote | 0x000F;
    case DriveState::kFault: return kRemote | 0x0008;
    default: return kRemote;
  }
}

double DriveSim::motor_torque(double angle_rate) const {
  if (state_ == DriveState::kOperationEnabled &&
      static_cast<int8_t>(od().get(0x6060)) == kCyclicSyncTorque) {
    return std::clamp(static_cast<double>(od().get(0x6071)) / 1000.0 * rated_, -rated_, rated_);
  }
  if (state_ == DriveState::kQuickStopActive) {
    return std::clamp(-0.5 * angle_rate, -rated_, rated_);  // brake the caster to rest
  }
  return 0.0;
}

void DriveSim::set_feedback(double angle, double rate, double torque_nm) {
  angle_ = angle;
  rate_ = rate;
  torque_ = torque_nm;
}

void DriveSim::before_tpdo(Duration /*now*/) {
  auto& o = od();
  o.set(0x6041, 0, statusword());
  o.set(0x6061, 0, o.get(0x6060));
  o.set(0x6064, 0, std::llround(angle_ * counts_per_rad_));
  o.set(0x606C, 0, std::llround(rate_ * counts_per_rad_));
  o.set(0x6077, 0, std::llround(torque_ / rated_ * 1000.0));
}

void DriveSim::inject_fault(uint16_t code, Duration /*now*/, std::vector<CanFrame>& tx) {
  state_ = DriveState::kFaultReactionActive;
  fault_pending_ = true;
  send_emcy(code, 0x01 | ((code >> 8) == 0x23 ? 0x02 : 0) | ((code >> 12) == 4 ? 0x08 : 0), tx);
}

void DriveSim::quick_stop(Duration now) {
  state_ = DriveState::kQuickStopActive;
  quick_stop_since_ = now;
}

void DriveSim::apply_controlword(uint16_t cw, Duration now) {
  const bool rising_reset = (cw & 0x80) && !(last_cw_ & 0x80);
  last_cw_ = cw;
  const bool shutdown = (cw & 0x87) == 0x06;
  const bool switch_on = (cw & 0x8F) == 0x07;
  const bool enable_op = (cw & 0x8F) == 0x0F;
  const bool disable_voltage = (cw & 0x82) == 0x00;
  const bool quick = (cw & 0x86) == 0x02;
  switch (state_) {
    case DriveState::kSwitchOnDisabled:
      if (shutdown) state_ = DriveState::kReadyToSwitchOn;
      break;
    case DriveState::kReadyToSwitchOn:
      if (switch_on) state_ = DriveState::kSwitchedOn;
      else if (enable_op) state_ = DriveState::kOperationEnabled;
      else if (disable_voltage || quick) state_ = DriveState::kSwitchOnDisabled;
      break;
    case DriveState::kSwitchedOn:
      if (enable_op) state_ = DriveState::kOperationEnabled;
      else if (shutdown) state_ = DriveState::kReadyToSwitchOn;
      else if (disable_voltage || quick) state_ = DriveState::kSwitchOnDisabled;
      break;
    case DriveState::kOperationEnabled:
      if (switch_on) state_ = DriveState::kSwitchedOn;
      else if (shutdown) state_ = DriveState::kReadyToSwitchOn;
      else if (disable_voltage) state_ = DriveState::kSwitchOnDisabled;
      else if (quick) quick_stop(now);
      break;
    case DriveState::kQuickStopActive: {
      const int16_t option = static_cast<int16_t>(od().get(0x605A));
      if (disable_voltage) state_ = DriveState::kSwitchOnDisabled;
      else if (enable_op && option >= 5 && option <= 8) state_ = DriveState::kOperationEnabled;
      break;
    }
    case DriveState::kFault:
      if (rising_reset) state_ = DriveState::kSwitchOnDisabled;
      break;
    default: break;
  }
}

void DriveSim::on_write(uint16_t index, uint8_t /*sub*/, Duration now,
                        std::vector<CanFrame>& /*tx*/) {
  if (index == 0x6040) apply_controlword(static_cast<uint16_t>(od().get(0x6040)), now);
}

void DriveSim::on_sync(Duration now, std::vector<CanFrame>& /*tx*/) {
  if (state_ == DriveState::kFaultReactionActive && fault_pending_) {
    state_ = DriveState::kFault;  // fault reaction takes one cycle here
    fault_pending_ = false;
  }
  if (state_ == DriveState::kQuickStopActive) {
    const int16_t option = static_cast<int16_t>(od().get(0x605A));
    if ((option <= 3) && now - quick_stop_since_ >= kQuickStopSettle)
      state_ = DriveState::kSwitchOnDisabled;
  }
}

void DriveSim::on_master_lost(Duration now, std::vector<CanFrame>& /*tx*/) {
  switch (static_cast<int16_t>(od().get(0x6007))) {
    case 1:  // fault; the 0x8130 EMCY has already been sent
      state_ = DriveState::kFaultReactionActive;
      fault_pending_ = true;
      break;
    case 2: state_ = DriveState::kSwitchOnDisabled; break;
    case 3:
      if (state_ == DriveState::kOperationEnabled) quick_stop(now);
      else state_ = DriveState::kSwitchOnDisabled;
      break;
    default: break;
  }
}

EncoderSim::EncoderSim(uint8_t node_id, std::string name)
    : CanopenSlave(node_id, std::move(name)) {}

void EncoderSim::add_profile_objects() {
  od().set(0x1000, 0, 0x00010196);  // CiA 406 encoder
  od().add(0x6004, 0, 4, 0, false, true);
  od().add(0x6030, 1, 2, 0, false, true, true);
}

void EncoderSim::before_tpdo(Duration /*now*/) { od().set(0x6004, 0, counts_); }

}  // namespace harc::walker_can_sim
