// The clearance guard (clearance_guard.hpp, Eq. C1–C3) on a hand-made room: 6 m × 4 m at 5 cm,
// walls one cell thick all round, and a wall across x ∈ [3.0, 3.1) from the south wall up to
// y = 2 (the north half of the room stays open: a wide door at x = 3).
#include "harc/walker_arbitration/clearance_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_maps.hpp"

namespace harc::walker_arbitration {
namespace {

const OccupancyMap& room() {
  static const OccupancyMap map = test::room(6.0, 4.0, {{3.0, 0.0, 3.1, 2.0}});
  return map;
}

const std::array<double, 2> kStraight{0.0, 0.0}, kStill{0.0, 0.0};

TEST(ClearanceGuard, ArcClearanceIsTheFootprintsLeastAlongTheArc) {
  const ClearanceGuardConfig c;
  // Straight east at y = 1: the front disc (0.55 ahead, r 0.3) meets the cross wall (its
  // cells from x = 3.0; cell centres 3.025) after 3.025 − 0.025 − 0.3 − 0.55 − 1.0 ≈ 1.15 m.
  const Pose2 p{1.0, 1.0, 0.0};
  EXPECT_GT(arc_clearance(room(), p, 0.0, 1.0, c), 0.1);
  EXPECT_LT(arc_clearance(room(), p, 0.0, 1.3, c), 0.0);
  // Nothing but the pose itself over a zero length: its footprint's clearance (y = 1 from the
  // south wall's cell centres at 0.025: 0.975 − 0.025 − 0.3 = 0.65; west wall farther).
  EXPECT_NEAR(arc_clearance(room(), p, 0.0, 0.0, c), 0.65, 0.03);
}

TEST(ClearanceGuard, NothingWhileThePresentTurnKeepsClear) {
  const ClearanceGuardConfig c;
  const WalkerGeometry g;
  // In the open northern half, heading east, 0.8 m/s: a 0.8 m arc ahead is clear.
  const ClearanceTorque t =
      clearance_torque(room(), {1.0, 3.0, 0.0}, 0.8, 0.0, kStraight, kStill, g, c);
  EXPECT_FALSE(t.active);
  EXPECT_EQ(t.torque.right, 0.0);
  EXPECT_EQ(t.torque.left, 0.0);
  EXPECT_GT(t.present_clearance, c.margin_m);
}

TEST(ClearanceGuard, SteersToTheNearestClearTurnAwayFromAWall) {
  const ClearanceGuardConfig c;
  const WalkerGeometry g;
  // Heading east straight at the cross wall at y = 0.75, the south wall 0.7 m to the right:
  // straight on hits the cross wall within the horizon, a right turn the south wall; the
  // nearest clear turn is to the left, so both casters are pulled left (CCW positive).
  const ClearanceTorque t =
      clearance_torque(room(), {1.9, 0.75, 0.0}, 0.8, 0.0, kStraight, kStill, g, c);
  ASSERT_TRUE(t.active);
  EXPECT_LT(t.present_clearance, c.margin_m);
  EXPECT_GT(t.guard_kappa, 0.0);
  EXPECT_GT(t.torque.right, 0.0);
  EXPECT_GT(t.torque.left, 0.0);
  EXPECT_LE(t.torque.left, c.max_torque_nm);
  EXPECT_GE(arc_clearance(room(), {1.9, 0.75, 0.0}, t.guard_kappa, 0.8, c), c.margin_m);
  // Drifting into the north wall heading east-north-east: the guard turns right.
  const ClearanceTorque north =
      clearance_torque(room(), {1.0, 3.4, 0.35}, 0.8, 0.0, kStraight, kStill, g, c);
  ASSERT_TRUE(north.active);
  EXPECT_LT(north.guard_kappa, 0.0);
  EXPECT_LT(north.torque.right, 0.0);
  EXPECT_LT(north.torque.left, 0.0);
}

TEST(ClearanceGuard, ATurnAlreadyClearingTheWallIsLeftAlone) {
  const ClearanceGuardConfig c;
  const WalkerGeometry g;
  // The same place as above heading at the wall, but the user already steers hard left:
  // κ_u from the casters at 0.9 rad (≈ 2.1 /m) clears the wall, so the guard does nothing.
  const std::array<double, 2> left{0.9, 0.9};
  const ClearanceTorque t =
      clearance_torque(room(), {1.9, 0.75, 0.0}, 0.8, 0.0, left, kStill, g, c);
  EXPECT_GT(t.present_kappa, 1.0);
  EXPECT_FALSE(t.active) << "present clearance " << t.present_clearance;
}

TEST(ClearanceGuard, NoPushWhenBackingOffOrStandingOrDisabledOrNotFinite) {
  ClearanceGuardConfig c;
  const WalkerGeometry g;
  const Pose2 at_wall{1.9, 0.75, 0.0};
  EXPECT_FALSE(clearance_torque(room(), at_wall, -0.2, 0.0, kStraight, kStill, g, c).active);
  EXPECT_FALSE(clearance_torque(room(), at_wall, 0.0, 0.0, kStraight, kStill, g, c).active);
  EXPECT_FALSE(
      clearance_torque(room(), at_wall, std::nan(""), 0.0, kStraight, kStill, g, c).active);
  EXPECT_FALSE(
      clearance_torque(room(), at_wall, 0.8, 0.0, {std::nan(""), 0.0}, kStill, g, c).active);
  c.enabled = false;
  EXPECT_FALSE(clearance_torque(room(), at_wall, 0.8, 0.0, kStraight, kStill, g, c).active);
}

TEST(ClearanceGuard, TravelIsSpeedAndAccelerationNeverPastTheStop) {
  EXPECT_DOUBLE_EQ(travel_distance(0.8, 0.0, 0.5), 0.4);
  EXPECT_DOUBLE_EQ(travel_distance(0.6, -0.4, 0.5), 0.25);  // 0.3 − ½ 0.4 0.25
  EXPECT_DOUBLE_EQ(travel_distance(0.4, -1.0, 0.5), 0.08);  // stops after 0.4 s: v²/2|a|
  EXPECT_DOUBLE_EQ(travel_distance(0.5, 0.4, 0.5), 0.3);    // 0.25 + ½ 0.4 0.25
  EXPECT_EQ(travel_distance(-0.2, 0.0, 0.5), 0.0);
  EXPECT_EQ(travel_distance(std::nan(""), 0.0, 0.5), 0.0);
}

TEST(ClearanceGuard, AWalkerSlowingToAStopBeforeTheWallIsNotTurned) {
  const ClearanceGuardConfig c;
  const WalkerGeometry g;
  // Heading east at the cross wall, the front disc 0.4 m from it (x = 3.0 − 0.025 − 0.3 − 0.55
  // − 0.4 ≈ 1.72): at a steady 0.9 m/s the 0.45 m ahead reaches it, so the guard turns; the
  // same speed braking at 2 m/s² stops within 0.2 m, so it does not (Eq. C4).
  const Pose2 p{1.72, 1.0, 0.0};
  EXPECT_TRUE(clearance_torque(room(), p, 0.9, 0.0, kStraight, kStill, g, c).active);
  EXPECT_FALSE(clearance_torque(room(), p, 0.9, -2.0, kStraight, kStill, g, c).active);
}

TEST(ClearanceGuard, WithinTheMarginOnlyClosingInCounts) {
  ClearanceGuardConfig c;
  c.margin_m = 0.05;  // a straight wall's clearances step by a cell (5 cm): 0.025 is within it
  const WalkerGeometry g;
  // 2.5 cm from the south wall (disc centres at y = 0.375: 0.35 − 0.025 − 0.3), running
  // parallel east: nothing ahead is nearer than now, so no alarm. Before the "closing in"
  // rule the pose itself tripped it and every turn tied, the hardest right winning.
  const Pose2 along{0.5, 0.375, 0.0};
  const double here = arc_clearance(room(), along, 0.0, 0.0, c);
  ASSERT_LT(here, c.margin_m);
  ASSERT_GT(here, 0.0);
  EXPECT_FALSE(clearance_torque(room(), along, 0.8, 0.0, kStraight, kStill, g, c).active);
  // Angled into that wall (heading −0.3 rad), it closes in: the guard turns left, away.
  const ClearanceTorque in =
      clearance_torque(room(), {0.5, 0.375, -0.3}, 0.8, 0.0, kStraight, kStill, g, c);
  ASSERT_TRUE(in.active);
  EXPECT_GT(in.guard_kappa, 0.0);
  EXPECT_GT(in.torque.right, 0.0);
  EXPECT_GT(in.torque.left, 0.0);
}

}  // namespace
}  // namespace harc::walker_arbitration
