#include "harc/can/cia402.hpp"

namespace harc::can {

const char* to_string(DriveState s) {
  switch (s) {
    case DriveState::kUnknown: return "unknown";
    case DriveState::kNotReadyToSwitchOn: return "not ready to switch on";
    case DriveState::kSwitchOnDisabled: return "switch on disabled";
    case DriveState::kReadyToSwitchOn: return "ready to switch on";
    case DriveState::kSwitchedOn: return "switched on";
    case DriveState::kOperationEnabled: return "operation enabled";
    case DriveState::kQuickStopActive: return "quick stop active";
    case DriveState::kFaultReactionActive: return "fault reaction active";
    case DriveState::kFault: return "fault";
  }
  return "?";
}

DriveState decode_statusword(uint16_t sw) {
  const uint16_t m4f = sw & 0x4F;
  const uint16_t m6f = sw & 0x6F;
  if (m4f == 0x00) return DriveState::kNotReadyToSwitchOn;
  if (m4f == 0x40) return DriveState::kSwitchOnDisabled;
  if (m6f == 0x21) return DriveState::kReadyToSwitchOn;
  if (m6f == 0x23) return DriveState::kSwitchedOn;
  if (m6f == 0x27) return DriveState::kOperationEnabled;
  if (m6f == 0x07) return DriveState::kQuickStopActive;
  if (m4f == 0x0F) return DriveState::kFaultReactionActive;
  if (m4f == 0x08) return DriveState::kFault;
  return DriveState::kUnknown;
}

uint16_t next_controlword(DriveState state, DriveGoal goal, uint16_t previous) {
  using namespace controlword;
  switch (goal) {
    case DriveGoal::kDisabled: return kDisableVoltage;
    case DriveGoal::kQuickStop:
      return state == DriveState::kOperationEnabled || state == DriveState::kQuickStopActive
                 ? kQuickStop
                 : kDisableVoltage;
    case DriveGoal::kFaultReset:
      if (state != DriveState::kFault) return kDisableVoltage;
      return (previous & kFaultReset) ? kDisableVoltage : kFaultReset;  // 0 then rising edge
    case DriveGoal::kEnabled:
      switch (state) {
        case DriveState::kSwitchOnDisabled: return kShutdown;
        case DriveState::kReadyToSwitchOn: return kSwitchOn;
        case DriveState::kSwitchedOn: return kEnableOperation;
        case DriveState::kOperationEnabled: return kEnableOperation;
        default: return kDisableVoltage;  // fault, quick stop, not ready, unknown
      }
  }
  return kDisableVoltage;
}

}  // namespace harc::can
