// Retreat (retreat.hpp, planner_loop.hpp): an arm at rest that a person reaches into backs
// away along the path it came by, gaining clearance at every step, instead of waiting to be
// touched; it does not when nothing is gained, and a loop without retreats keeps waiting.
#include "harc/manipulator_planner/retreat.hpp"

#include "harc/manipulator_planner/baseline_planners.hpp"
#include "harc/manipulator_planner/planner_loop.hpp"
#include "harc/manipulator_planner/speed_separation.hpp"
#include "harc/manipulator_planner/time_parameterization.hpp"

#include "planner_fixture.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace mp = harc::manipulator_planner;
using harc::Time;

namespace {

const mp::Joints& tray() {
  static const mp::Joints q = mp::default_task_loop(cell()).front().goal;
  return q;
}

std::vector<mp::Capsule> capsules_of(const mp::ObservedSkeleton& s) {
  return mp::body_capsules(s.position, s.tracking, mp::HumanModelConfig{});
}

/// The hand beyond the tray's TCP, on the side away from home, at `gap` m of clearance to the
/// arm at the tray (found by bisection on the distance along that direction).
mp::ObservedSkeleton hand_beyond_tray(const mp::CollisionChecker& checker, double gap) {
  const Eigen::Vector3d at = cell().arm.tcp_in_world(tray()).translation();
  const Eigen::Vector3d away =
      (at - cell().arm.tcp_in_world(cell().home).translation()).normalized();
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double d =
        checker.distance_to_human(tray(), capsules_of(person_with_hand_at(at + away * mid)))
            .distance;
    (d < gap ? lo : hi) = mid;
  }
  return person_with_hand_at(at + away * hi);
}

TEST(Retreat, BacksAlongTheTravelledPathAndGainsClearance) {
  const mp::CollisionChecker checker(cell());
  const mp::Trajectory came = mp::rest_to_rest({cell().home, tray()}, cell().arm.limits());
  const auto person = capsules_of(hand_beyond_tray(checker, 0.10));
  const mp::RetreatConfig config;
  const mp::RetreatPath path = mp::retreat_path(checker, came, came.duration(), person, config);
  ASSERT_GE(path.waypoints.size(), 2U);
  EXPECT_EQ(path.waypoints.front(), tray());
  EXPECT_NEAR(path.from_clearance_m, 0.10, 1e-3);
  EXPECT_GE(path.to_clearance_m, path.from_clearance_m + config.min_gain_m);
  EXPECT_LE(came.duration() - path.to_tau_s, config.lookback_s + 1e-9);
  // The end lies on the travelled path and is as clear as reported.
  const mp::Joints end = came.at(path.to_tau_s).q;
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(path.waypoints.back()[j], end[j], 1e-12);
  EXPECT_NEAR(checker.distance_to_human(end, person).distance, path.to_clearance_m, 1e-9);
  // Moving away all the way: the clearance never drops below the start's along the way back.
  for (const mp::Joints& q : mp::interpolate_segment(path.waypoints.front(), path.waypoints.back()))
    EXPECT_GE(checker.distance_to_human(q, person).distance, path.from_clearance_m - 1e-3);
}

TEST(Retreat, NoRetreatWhenTheWayBackLeadsTowardsThePerson) {
  const mp::CollisionChecker checker(cell());
  // The arm came from the tray to home; the person is beyond the tray: going back approaches.
  const mp::Trajectory came = mp::rest_to_rest({tray(), cell().home}, cell().arm.limits());
  const auto person = capsules_of(hand_beyond_tray(checker, 0.10));
  const mp::RetreatPath path =
      mp::retreat_path(checker, came, came.duration(), person, mp::RetreatConfig{});
  EXPECT_TRUE(path.waypoints.empty());
  EXPECT_TRUE(mp::retreat_path(checker, came, came.duration(), {}, {}).waypoints.empty());
  mp::RetreatConfig bad;
  bad.speed_fraction = 0.0;
  EXPECT_THROW(mp::retreat_path(checker, came, 0.0, person, bad), harc::InvalidArgument);
}

/// Drives the loop (stop_and_go planner, a perfect arm) to the tray, then puts the hand
/// `gap` m from the stopped arm. @return the largest separation over the next `seconds`
struct AfterReach {
  double first_separation = 0, max_separation = 0, min_separation = 1e9;
  std::int64_t retreats = 0;
};
AfterReach reach_into_stopped_arm(bool retreats, double gap, double seconds) {
  const mp::CollisionChecker checker(cell());
  mp::StopAndGoPlanner planner(cell(), checker);
  mp::PlannerTraits traits;
  traits.retreats = retreats;
  mp::PlannerLoopConfig config;
  config.dwell_s = 60.0;  // stays at the tray: the person comes to an arm at rest
  mp::PlannerLoop loop(cell(), checker, planner, traits, config);
  const double dt = 0.002;
  Time now = Time::from_seconds(5);
  mp::Joints q = cell().home;
  mp::LoopOutput out;
  for (int i = 0; i < 20000 && !out.status.dwelling; ++i) {
    loop.on_joint_state(now, q);
    out = loop.step(now, dt);
    q = *out.setpoint;
    now += harc::from_seconds(dt);
  }
  EXPECT_TRUE(out.status.dwelling) << "never reached the tray";
  const mp::ObservedSkeleton person = hand_beyond_tray(checker, gap);
  AfterReach r;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    loop.on_joint_state(now, q);
    loop.on_skeleton(now, person, true);
    out = loop.step(now, dt);
    q = *out.setpoint;
    if (i == 0) r.first_separation = out.status.separation_m;
    r.max_separation = std::max(r.max_separation, out.status.separation_m);
    r.min_separation = std::min(r.min_separation, out.status.separation_m);
    now += harc::from_seconds(dt);
  }
  r.retreats = out.status.retreats;
  return r;
}

TEST(Retreat, TheLoopBacksAwayFromAHandReachingIntoTheStoppedArm) {
  const double inside = 0.5 * mp::protective_separation_at_rest(mp::SsmConfig{});
  const AfterReach with = reach_into_stopped_arm(true, inside, 2.0);
  EXPECT_NEAR(with.first_separation, inside, 1e-3);
  EXPECT_GE(with.retreats, 1);
  EXPECT_GE(with.max_separation, with.first_separation + mp::RetreatConfig{}.min_gain_m);
  EXPECT_GE(with.min_separation, with.first_separation - 1e-3) << "it moved towards the hand";
  // Without retreats the arm waits where it is, inside S_p.
  const AfterReach without = reach_into_stopped_arm(false, inside, 2.0);
  EXPECT_EQ(without.retreats, 0);
  EXPECT_NEAR(without.max_separation, inside, 1e-3);
}

}  // namespace
