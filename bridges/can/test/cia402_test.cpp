#include "harc/can/cia402.hpp"

#include <gtest/gtest.h>

namespace harc::can {
namespace {

using namespace controlword;

TEST(Cia402, StatuswordTable) {
  EXPECT_EQ(decode_statusword(0x0000), DriveState::kNotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0250),
            DriveState::kSwitchOnDisabled);  // 0x40 + remote/voltage bits
  EXPECT_EQ(decode_statusword(0x0231), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), DriveState::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0237), DriveState::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x0217), DriveState::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x021F), DriveState::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(0x0218), DriveState::kFault);
  EXPECT_EQ(decode_statusword(0x0208), DriveState::kFault);
}

TEST(Cia402, EnableSequenceOneStepPerCycle) {
  EXPECT_EQ(next_controlword(DriveState::kSwitchOnDisabled, DriveGoal::kEnabled, 0), kShutdown);
  EXPECT_EQ(next_controlword(DriveState::kReadyToSwitchOn, DriveGoal::kEnabled, kShutdown),
            kSwitchOn);
  EXPECT_EQ(next_controlword(DriveState::kSwitchedOn, DriveGoal::kEnabled, kSwitchOn),
            kEnableOperation);
  EXPECT_EQ(next_controlword(DriveState::kOperationEnabled, DriveGoal::kEnabled, kEnableOperation),
            kEnableOperation);
}

TEST(Cia402, NeverEnablesOutOfFaultOrQuickStop) {
  EXPECT_EQ(next_controlword(DriveState::kFault, DriveGoal::kEnabled, 0), kDisableVoltage);
  EXPECT_EQ(next_controlword(DriveState::kFaultReactionActive, DriveGoal::kEnabled, 0),
            kDisableVoltage);
  EXPECT_EQ(next_controlword(DriveState::kQuickStopActive, DriveGoal::kEnabled, kQuickStop),
            kDisableVoltage)
      << "via switch on disabled, not straight back to enabled";
  EXPECT_EQ(next_controlword(DriveState::kUnknown, DriveGoal::kEnabled, 0), kDisableVoltage);
}

TEST(Cia402, FaultResetNeedsARisingEdge) {
  EXPECT_EQ(next_controlword(DriveState::kFault, DriveGoal::kFaultReset, kEnableOperation),
            kFaultReset);
  EXPECT_EQ(next_controlword(DriveState::kFault, DriveGoal::kFaultReset, kFaultReset),
            kDisableVoltage)
      << "bit 7 was high: drop it first";
  EXPECT_EQ(next_controlword(DriveState::kFault, DriveGoal::kFaultReset, kDisableVoltage),
            kFaultReset);
  EXPECT_EQ(next_controlword(DriveState::kSwitchOnDisabled, DriveGoal::kFaultReset, kFaultReset),
            kDisableVoltage);
}

TEST(Cia402, QuickStopAndDisable) {
  EXPECT_EQ(
      next_controlword(DriveState::kOperationEnabled, DriveGoal::kQuickStop, kEnableOperation),
      kQuickStop);
  EXPECT_EQ(next_controlword(DriveState::kQuickStopActive, DriveGoal::kQuickStop, kQuickStop),
            kQuickStop);
  EXPECT_EQ(next_controlword(DriveState::kSwitchedOn, DriveGoal::kQuickStop, kSwitchOn),
            kDisableVoltage);
  EXPECT_EQ(next_controlword(DriveState::kOperationEnabled, DriveGoal::kDisabled, kEnableOperation),
            kDisableVoltage);
}

}  // namespace
}  // namespace harc::can
