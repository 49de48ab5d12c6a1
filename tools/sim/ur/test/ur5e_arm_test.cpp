#include "harc/ur_sim/ur5e_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace harc::ur_sim;

namespace {
constexpr double kDt = 0.002;
double max_abs(const Joints& j) {
  double m = 0;
  for (double v : j) m = std::max(m, std::abs(v));
  return m;
}
}  // namespace

TEST(Ur5eArm, ServoFollowsWithinJointSpeedLimit) {
  Ur5eArm arm({0, 0, 0, 0, 0, 0});
  arm.servo({1.0, -0.5, 0, 0, 0, 0.01});
  double peak = 0;
  for (int i = 0; i < 100; ++i) {
    arm.step(kDt, 1.0);
    peak = std::max(peak, max_abs(arm.qd()));
  }
  EXPECT_LE(peak, M_PI + 1e-12);
  EXPECT_NEAR(peak, M_PI, 1e-9);                    // the 1 rad joint was speed-limited
  EXPECT_NEAR(arm.q()[0], 100 * kDt * M_PI, 1e-9);  // 0.2 s at 180 °/s
  EXPECT_NEAR(arm.q()[5], 0.01, 1e-12);             // a small step is reached at once
  for (int i = 0; i < 200; ++i) arm.step(kDt, 1.0);
  EXPECT_NEAR(arm.q()[0], 1.0, 1e-12);
}

TEST(Ur5eArm, SpeedScalingScalesTheLimit) {
  Ur5eArm arm({0, 0, 0, 0, 0, 0});
  arm.servo({1, 0, 0, 0, 0, 0});
  arm.step(kDt, 0.5);
  EXPECT_NEAR(arm.qd()[0], M_PI / 2, 1e-9);
  arm.speed({5, 0, 0, 0, 0, -0.1});
  arm.step(kDt, 0.25);
  EXPECT_NEAR(arm.qd()[0], M_PI / 4, 1e-9);
  EXPECT_NEAR(arm.qd()[5], -0.1, 1e-12);
}

TEST(Ur5eArm, HoldDeceleratesToStandstill) {
  Ur5eArm arm({0, 0, 0, 0, 0, 0});
  arm.speed({1, 0, 0, 0, 0, 0});
  arm.step(kDt, 1.0);
  arm.hold();
  int steps = 0;
  while (max_abs(arm.qd()) > 0 && steps < 1000) {
    arm.step(kDt, 1.0);
    ++steps;
  }
  EXPECT_NEAR(steps * kDt, 1.0 / 4.0, 2 * kDt);  // 1 rad/s at 4 rad/s²
  const double q = arm.q()[0];
  arm.step(kDt, 1.0);
  EXPECT_DOUBLE_EQ(arm.q()[0], q);
}

TEST(Ur5eArm, TrajectoryReachesPointsOnTimeAndReportsDone) {
  Ur5eArm arm({0, 0, 0, 0, 0, 0});
  arm.trajectory({{{0.5, 0, 0, 0, 0, 0}, {0.5, 0, 0, 0, 0, 0}, 1.0},
                  {{1.0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0}, 1.0}});
  for (int i = 0; i < 500; ++i) arm.step(kDt, 1.0);
  EXPECT_NEAR(arm.q()[0], 0.5, 1e-6);
  EXPECT_FALSE(arm.trajectory_done());
  for (int i = 0; i < 505; ++i) arm.step(kDt, 1.0);
  EXPECT_TRUE(arm.trajectory_done());
  EXPECT_NEAR(arm.q()[0], 1.0, 1e-6);
}

TEST(Ur5eArm, TrajectoryTimeStretchesWithSpeedScaling) {
  Ur5eArm arm({0, 0, 0, 0, 0, 0});
  arm.trajectory({{{0.5, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0}, 1.0}});
  for (int i = 0; i < 510; ++i) arm.step(kDt, 0.5);
  EXPECT_FALSE(arm.trajectory_done());
  EXPECT_NEAR(arm.q()[0], 0.25, 0.01);  // half way in time → half way (symmetric cubic)
  for (int i = 0; i < 510; ++i) arm.step(kDt, 0.5);
  EXPECT_TRUE(arm.trajectory_done());
}

TEST(Ur5eArm, ForwardKinematicsAtZeroAndAtAKnownPose) {
  // q = 0: arm stretched along −x: x = a2 + a3, y = −(d4 + d6), z = d1 − d5.
  auto p = Ur5eArm::forward_kinematics({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(p[0], -0.425 - 0.3922, 1e-9);
  EXPECT_NEAR(p[1], -(0.1333 + 0.0996), 1e-9);
  EXPECT_NEAR(p[2], 0.1625 - 0.0997, 1e-9);
  // Base rotation by π/2 rotates the position about z.
  auto r = Ur5eArm::forward_kinematics({M_PI / 2, 0, 0, 0, 0, 0});
  EXPECT_NEAR(r[0], 0.1333 + 0.0996, 1e-9);
  EXPECT_NEAR(r[1], -0.425 - 0.3922, 1e-9);
  EXPECT_NEAR(r[2], p[2], 1e-9);
}
