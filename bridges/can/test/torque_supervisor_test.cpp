// TorqueSupervisor on its own, on plain values and simulated time: rejection, clamp, slew,
// arming and expiry of the watchdog, trips, enable refusals, fault reset goals.
#include "harc/can/torque_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace harc::can {
namespace {

using namespace std::chrono_literals;

TorqueSupervisorConfig config() {
  TorqueSupervisorConfig c;
  c.limits = {TorqueLimits{0.8, 5.0, 40.0}, TorqueLimits{0.8, 5.0, 40.0}};
  c.watchdog = 50ms;
  return c;
}

DriveInputs ready() {
  DriveInputs in;
  in.state = {DriveState::kOperationEnabled, DriveState::kOperationEnabled};
  in.configured = {true, true};
  return in;
}

// Enabled at t = 0 with both drives ready.
struct Enabled {
  Enabled() { s.enable(Duration(0)); }
  TorqueSupervisor s{config()};
};

TEST(TorqueSupervisor, NoTorqueBeforeEnableNorBeforeTheFirstCommand) {
  TorqueSupervisor s(config());
  const auto r = s.command({0.3, 0.3}, ready(), 0ms);
  EXPECT_EQ(r.verdict, TorqueVerdict::kNotEnabled);
  EXPECT_FALSE(r.forward());
  EXPECT_FALSE(s.torque_active(ready()));
  s.enable(10ms);
  EXPECT_EQ(s.goal(0), DriveGoal::kEnabled);
  EXPECT_FALSE(s.torque_active(ready())) << "armed by the first command only";
  EXPECT_FALSE(s.watchdog_expired(500ms)) << "not armed: no watchdog";
  EXPECT_EQ(s.command({0.3, -0.3}, ready(), 20ms).verdict, TorqueVerdict::kApplied);
  EXPECT_TRUE(s.torque_active(ready()));
  EXPECT_DOUBLE_EQ(s.applied()[0], 0.0) << "slew starts when the watchdog arms";
}

TEST(TorqueSupervisor, RejectsNotFiniteAndOutOfRangeWithoutFeedingTheWatchdog) {
  Enabled e;
  ASSERT_EQ(e.s.command({0.1, 0.1}, ready(), 0ms).verdict, TorqueVerdict::kApplied);
  EXPECT_EQ(e.s.command({NAN, 0.1}, ready(), 30ms).verdict, TorqueVerdict::kRejectedNotFinite);
  EXPECT_EQ(e.s.command({0.1, -INFINITY}, ready(), 30ms).verdict,
            TorqueVerdict::kRejectedNotFinite);
  EXPECT_EQ(e.s.command({0.1, -5.01}, ready(), 30ms).verdict, TorqueVerdict::kRejectedRange);
  EXPECT_FALSE(e.s.command({6.0, 0.0}, ready(), 30ms).clamped) << "rejected, not clamped";
  EXPECT_FALSE(e.s.watchdog_expired(49ms));
  ASSERT_TRUE(e.s.watchdog_expired(50ms));
  EXPECT_EQ(*e.s.watchdog_expired(50ms), 50ms);
}

TEST(TorqueSupervisor, ClampsThenSlewsOnCommandsAndCycles) {
  Enabled e;
  auto r = e.s.command({2.0, -2.0}, ready(), 0ms);
  EXPECT_EQ(r.verdict, TorqueVerdict::kClamped);
  EXPECT_TRUE(r.clamped);
  EXPECT_TRUE(r.forward());
  e.s.command({2.0, -2.0}, ready(), 10ms);  // 40 N·m/s for 10 ms: 0.4
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.4);
  EXPECT_DOUBLE_EQ(e.s.applied()[1], -0.4);
  e.s.cycle(ready(), 15ms);
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.6);
  e.s.cycle(ready(), 40ms);
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.8) << "never beyond the clamp";
  e.s.command({-0.8, 0.8}, ready(), 45ms);
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.6) << "slew limited on the way down too";
  r = e.s.command({0.1, 0.1}, ready(), 45ms);
  EXPECT_EQ(r.verdict, TorqueVerdict::kApplied);
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.6) << "no time passed: no step";
}

TEST(TorqueSupervisor, TorqueNeedsBothDrivesConfiguredEnabledAndTheBusOn) {
  Enabled e;
  e.s.command({0.3, 0.3}, ready(), 0ms);
  ASSERT_TRUE(e.s.torque_active(ready()));
  DriveInputs in = ready();
  in.state[1] = DriveState::kSwitchedOn;
  EXPECT_FALSE(e.s.torque_active(in));
  EXPECT_EQ(e.s.command({0.3, 0.3}, in, 10ms).verdict, TorqueVerdict::kNotEnabled);
  in = ready();
  in.configured[0] = false;
  EXPECT_FALSE(e.s.torque_active(in));
  in = ready();
  in.bus_off = true;
  EXPECT_FALSE(e.s.torque_active(in));
  e.s.command({0.3, 0.3}, ready(), 20ms);
  e.s.cycle(in, 30ms);
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.0) << "a cycle without torque drops it to 0";
}

TEST(TorqueSupervisor, TripZeroesAndNeedsEnableButKeepsAPendingFaultReset) {
  Enabled e;
  e.s.command({0.3, 0.3}, ready(), 0ms);
  e.s.cycle(ready(), 100ms);
  ASSERT_GT(e.s.applied()[0], 0.0);
  DriveInputs faulted = ready();
  faulted.state[1] = DriveState::kFault;
  ASSERT_EQ(e.s.faulted_drive(faulted), 1);
  EXPECT_EQ(e.s.fault_reset(faulted), (std::array<bool, 2>{false, true}));
  EXPECT_TRUE(e.s.trip()) << "was enabled";
  EXPECT_FALSE(e.s.trip()) << "second trip: already off";
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.0);
  EXPECT_EQ(e.s.goal(0), DriveGoal::kDisabled);
  EXPECT_EQ(e.s.goal(1), DriveGoal::kFaultReset);
  EXPECT_FALSE(e.s.faulted_drive(faulted)) << "only while enable is requested";
  EXPECT_EQ(e.s.command({0.3, 0.3}, ready(), 110ms).verdict, TorqueVerdict::kNotEnabled);
  e.s.settle_fault_resets(faulted);
  EXPECT_EQ(e.s.goal(1), DriveGoal::kFaultReset) << "still in fault";
  e.s.settle_fault_resets(ready());
  EXPECT_EQ(e.s.goal(1), DriveGoal::kDisabled);
}

TEST(TorqueSupervisor, WatchdogStopsFromTheSupervisorsSide) {
  Enabled quick;
  quick.s.command({0.3, 0.3}, ready(), 0ms);
  ASSERT_TRUE(quick.s.watchdog_expired(50ms));
  quick.s.trip();
  quick.s.quick_stop();
  EXPECT_EQ(quick.s.goal(0), DriveGoal::kQuickStop);
  EXPECT_FALSE(quick.s.watchdog_expired(100ms)) << "fires once";

  Enabled zero;
  zero.s.command({0.3, 0.3}, ready(), 0ms);
  zero.s.cycle(ready(), 10ms);
  zero.s.inhibit();
  EXPECT_DOUBLE_EQ(zero.s.applied()[0], 0.0);
  EXPECT_EQ(zero.s.goal(0), DriveGoal::kEnabled) << "zero_torque: drives stay enabled";
  EXPECT_FALSE(zero.s.torque_active(ready()));
  EXPECT_FALSE(zero.s.watchdog_expired(200ms));
  EXPECT_EQ(zero.s.command({0.3, 0.3}, ready(), 200ms).verdict, TorqueVerdict::kNotEnabled)
      << "until enable";
  EXPECT_FALSE(zero.s.command_stream_lost(200ms)) << "nothing to stop";
  zero.s.enable(210ms);
  EXPECT_EQ(zero.s.command({0.3, 0.3}, ready(), 220ms).verdict, TorqueVerdict::kApplied);
}

TEST(TorqueSupervisor, LostCommandStreamExpiresTheWatchdogAtOnce) {
  TorqueSupervisor s(config());
  EXPECT_FALSE(s.command_stream_lost(0ms)) << "not enabled";
  s.enable(0ms);
  ASSERT_TRUE(s.command_stream_lost(5ms)) << "even before the first command";
  ASSERT_TRUE(s.watchdog_expired(5ms));
  EXPECT_EQ(*s.watchdog_expired(5ms), 50ms);
}

TEST(TorqueSupervisor, EnableIsRefusedForAnUnconfiguredOrFaultedDriveOrBusOff) {
  TorqueSupervisor s(config());
  EXPECT_FALSE(s.check_enable(ready()));
  DriveInputs in = ready();
  in.configured[1] = false;
  in.state[0] = DriveState::kFaultReactionActive;
  auto r = s.check_enable(in);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->reason, EnableRefusal::Reason::kFault) << "right drive first";
  EXPECT_EQ(r->drive, 0);
  in.state[0] = DriveState::kSwitchOnDisabled;
  r = s.check_enable(in);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->reason, EnableRefusal::Reason::kNotConfigured);
  EXPECT_EQ(r->drive, 1);
  in = ready();
  in.bus_off = true;
  r = s.check_enable(in);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->reason, EnableRefusal::Reason::kBusOff);
  in = ready();
  in.state = {DriveState::kSwitchOnDisabled, DriveState::kSwitchOnDisabled};
  EXPECT_FALSE(s.check_enable(in)) << "enable is what brings them to Operation enabled";
}

TEST(TorqueSupervisor, DisableZeroesEverything) {
  Enabled e;
  e.s.command({0.3, 0.3}, ready(), 0ms);
  e.s.cycle(ready(), 10ms);
  e.s.disable();
  EXPECT_DOUBLE_EQ(e.s.applied()[0], 0.0);
  EXPECT_EQ(e.s.goal(1), DriveGoal::kDisabled);
  EXPECT_FALSE(e.s.enable_requested());
  EXPECT_FALSE(e.s.watchdog_expired(1s));
}

TEST(TorqueSupervisor, ConfigComesFromTheDeviceFile) {
  DeviceConfig d;
  d.drives[1].max_torque_nm = 0.7;
  d.drives[1].reject_torque_nm = 3.0;
  d.drives[1].slew_nm_per_s = 12.0;
  d.watchdog = 80ms;
  const TorqueSupervisorConfig c = torque_supervisor_config(d);
  EXPECT_DOUBLE_EQ(c.limits[1].max_nm, 0.7);
  EXPECT_DOUBLE_EQ(c.limits[1].reject_nm, 3.0);
  EXPECT_DOUBLE_EQ(c.limits[1].slew_nm_per_s, 12.0);
  EXPECT_EQ(c.watchdog, 80ms);
}

}  // namespace
}  // namespace harc::can
