// The safety logic with time passed in: silence stops the arm, reconnect forgets commands,
// bad targets never reach a reverse message.
#include "harc/ur/motion_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace harc::ur;
using harc::Duration;
using namespace std::chrono_literals;

namespace {

RobotState state_at(std::array<double, 6> q, int32_t safety = 1) {
  RobotState s;
  s.actual_q = q;
  s.safety_mode = safety;
  s.robot_mode = 7;
  return s;
}

class SupervisorTest : public ::testing::Test {
 protected:
  SupervisorTest() : sup(SupervisorConfig{}) {
    sup.on_program_connected(Duration(0));
    sup.on_state(state_at({0, -1.5, 1.5, 0, 1.5, 0}), Duration(0));
  }
  MotionSupervisor sup;
  const std::vector<double> home{0, -1.5, 1.5, 0, 1.5, 0};
};

}  // namespace

TEST_F(SupervisorTest, IdleUntilFirstCommand) {
  auto out = sup.tick(Duration(2ms));
  EXPECT_EQ(out.reverse.mode, ec::ControlMode::kIdle);
  EXPECT_EQ(out.reverse.read_timeout_ms, 20);
}

TEST_F(SupervisorTest, ServoForwardsFixedPointTarget) {
  auto q = home;
  q[0] = 0.1;
  ASSERT_EQ(sup.servo(q, Duration(1ms)), CommandStatus::kAccepted);
  auto out = sup.tick(Duration(2ms));
  EXPECT_EQ(out.reverse.mode, ec::ControlMode::kServoj);
  EXPECT_EQ(out.reverse.words[0], 100000);
  EXPECT_EQ(out.reverse.words[1], -1500000);
}

TEST_F(SupervisorTest, SilenceStopsTheArmOnceAndCounts) {
  ASSERT_EQ(sup.servo(home, Duration(0)), CommandStatus::kAccepted);
  EXPECT_EQ(sup.tick(Duration(100ms)).reverse.mode,
            ec::ControlMode::kServoj);  // at the limit: still fresh
  auto out = sup.tick(Duration(101ms));
  EXPECT_TRUE(out.command_timed_out);
  EXPECT_EQ(out.reverse.mode, ec::ControlMode::kIdle);
  EXPECT_EQ(sup.mode(), MotionMode::kIdle);
  EXPECT_EQ(sup.counters().command_timeouts, 1);
  out = sup.tick(Duration(200ms));
  EXPECT_FALSE(out.command_timed_out);
  EXPECT_EQ(out.reverse.mode, ec::ControlMode::kIdle);
}

TEST_F(SupervisorTest, ReconnectForgetsCommandsUntilANewOneArrives) {
  ASSERT_EQ(sup.servo(home, Duration(0)), CommandStatus::kAccepted);
  sup.on_program_disconnected(Duration(5ms));
  sup.on_program_connected(Duration(10ms));
  EXPECT_EQ(sup.tick(Duration(12ms)).reverse.mode, ec::ControlMode::kIdle);
  ASSERT_EQ(sup.servo(home, Duration(14ms)), CommandStatus::kAccepted);
  EXPECT_EQ(sup.tick(Duration(16ms)).reverse.mode, ec::ControlMode::kServoj);
  sup.on_stream_restarted(Duration(20ms));
  EXPECT_EQ(sup.tick(Duration(22ms)).reverse.mode, ec::ControlMode::kIdle);
  // no state since the restart: commands wait for one
  EXPECT_EQ(sup.servo(home, Duration(23ms)), CommandStatus::kNotReady);
}

TEST_F(SupervisorTest, BadServoTargetsRejectedAndCounted) {
  auto q = home;
  q[2] = std::nan("");
  EXPECT_EQ(sup.servo(q, Duration(1ms)), CommandStatus::kNotFinite);
  q[2] = 3.5;  // elbow limit ±π
  EXPECT_EQ(sup.servo(q, Duration(1ms)), CommandStatus::kOutOfLimits);
  q[2] = 1.5 + 0.6;
  EXPECT_EQ(sup.servo(q, Duration(1ms)), CommandStatus::kTooFar);
  EXPECT_EQ(sup.servo({0, 0, 0}, Duration(1ms)), CommandStatus::kWrongSize);
  EXPECT_EQ(sup.counters().rejected_commands, 4);
  EXPECT_EQ(sup.tick(Duration(2ms)).reverse.mode, ec::ControlMode::kIdle);
}

TEST_F(SupervisorTest, ProtectiveStopForgetsCommands) {
  ASSERT_EQ(sup.servo(home, Duration(0)), CommandStatus::kAccepted);
  sup.on_state(state_at({0, -1.5, 1.5, 0, 1.5, 0}, 3), Duration(1ms));
  EXPECT_EQ(sup.tick(Duration(2ms)).reverse.mode, ec::ControlMode::kIdle);
  EXPECT_EQ(sup.servo(home, Duration(3ms)), CommandStatus::kSafetyStop);
  EXPECT_EQ(sup.counters().safety_stops, 1);
  sup.on_state(state_at({0, -1.5, 1.5, 0, 1.5, 0}, 1), Duration(4ms));
  EXPECT_EQ(sup.servo(home, Duration(5ms)), CommandStatus::kAccepted);
}

TEST_F(SupervisorTest, TrajectoryStartNoopResultAndServoBusy) {
  std::vector<Waypoint> traj = {{{0.2, -1.5, 1.5, 0, 1.5, 0}, {}, 1.0},
                                {{0.4, -1.5, 1.5, 0, 1.5, 0}, {}, 2.0}};
  ASSERT_EQ(sup.trajectory(traj, Duration(0)), CommandStatus::kAccepted);
  auto out = sup.tick(Duration(2ms));
  EXPECT_EQ(out.reverse.mode, ec::ControlMode::kForward);
  EXPECT_EQ(out.reverse.words[0], static_cast<int32_t>(ec::TrajectoryAction::kStart));
  EXPECT_EQ(out.reverse.words[1], 2);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_DOUBLE_EQ(out.points[1].duration, 1.0);
  EXPECT_DOUBLE_EQ(out.points[1].positions[0], 0.4);
  out = sup.tick(Duration(4ms));
  EXPECT_EQ(out.reverse.words[0], static_cast<int32_t>(ec::TrajectoryAction::kNoop));
  EXPECT_TRUE(out.points.empty());
  EXPECT_EQ(sup.servo(home, Duration(5ms)), CommandStatus::kBusy);
  sup.on_trajectory_result(ec::TrajectoryResult::kSuccess, Duration(2s));
  EXPECT_EQ(sup.mode(), MotionMode::kIdle);
  EXPECT_EQ(sup.tick(Duration(2002ms)).reverse.mode, ec::ControlMode::kIdle);
}

TEST_F(SupervisorTest, ProgramLossAbortsTheRunningTrajectory) {
  ASSERT_EQ(sup.trajectory({{{0.2, -1.5, 1.5, 0, 1.5, 0}, {}, 1.0}}, Duration(0)),
            CommandStatus::kAccepted);
  sup.tick(Duration(2ms));
  EXPECT_EQ(sup.on_program_disconnected(Duration(3ms)), 1);
  EXPECT_EQ(sup.on_program_connected(Duration(4ms)), 0);
  EXPECT_EQ(sup.tick(Duration(6ms)).reverse.mode, ec::ControlMode::kIdle);
}

TEST_F(SupervisorTest, StopCancelsARunningTrajectory) {
  ASSERT_EQ(sup.trajectory({{{0.2, -1.5, 1.5, 0, 1.5, 0}, {}, 1.0}}, Duration(0)),
            CommandStatus::kAccepted);
  sup.tick(Duration(2ms));
  sup.stop(Duration(3ms));
  auto out = sup.tick(Duration(4ms));
  EXPECT_EQ(out.reverse.mode, ec::ControlMode::kForward);
  EXPECT_EQ(out.reverse.words[0], static_cast<int32_t>(ec::TrajectoryAction::kCancel));
  EXPECT_EQ(sup.tick(Duration(6ms)).reverse.mode, ec::ControlMode::kIdle);
}

TEST_F(SupervisorTest, InfeasibleOrBadTrajectoriesRejected) {
  // 1 rad in 0.1 s: 10 rad/s > π rad/s
  EXPECT_EQ(sup.trajectory({{{1.0, -1.5, 1.5, 0, 1.5, 0}, {}, 0.1}}, Duration(0)),
            CommandStatus::kInfeasible);
  EXPECT_EQ(sup.trajectory(
                {{{0.1, -1.5, 1.5, 0, 1.5, 0}, {}, 1.0}, {{0.1, -1.5, 1.5, 0, 1.5, 0}, {}, 1.0}},
                Duration(0)),
            CommandStatus::kInfeasible);
  EXPECT_EQ(sup.trajectory({{{0.1, -1.5, 1.5, 0, 1.5, 0}, {0, 0, 0, 0, 0, 4.0}, 1.0}}, Duration(0)),
            CommandStatus::kOutOfLimits);
  EXPECT_EQ(sup.trajectory({{{0.1, -1.5, std::nan(""), 0, 1.5, 0}, {}, 1.0}}, Duration(0)),
            CommandStatus::kNotFinite);
  EXPECT_EQ(sup.trajectory({}, Duration(0)), CommandStatus::kWrongSize);
  EXPECT_EQ(sup.counters().rejected_commands, 5);
  EXPECT_EQ(sup.tick(Duration(2ms)).reverse.mode, ec::ControlMode::kIdle);
}

TEST(SupervisorConfigTest, RejectsBadConfigAndClampsTimeout) {
  SupervisorConfig c;
  c.command_timeout = Duration(0);
  EXPECT_THROW(MotionSupervisor{c}, harc::InvalidArgument);
  c = SupervisorConfig{};
  c.limits.min_position[1] = 7;
  EXPECT_THROW(MotionSupervisor{c}, harc::InvalidArgument);
  c = SupervisorConfig{};
  c.read_timeout_ms = 1000;
  EXPECT_EQ(MotionSupervisor{c}.config().read_timeout_ms, 200);
}
