#include "harc/walker_can_sim/simulated_user.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "harc/walker_can_sim/walker_world_sim.hpp"

namespace harc::walker_can_sim {
namespace {

struct Outcome {
  bool arrived = false;
  double time_s = 0.0;
  std::uint32_t collisions = 0;
  double min_clearance = 0.0;
  double max_lane_offset = 0.0;  ///< |y − 3.7| in the middle of the crossing's west–east arm
  double max_motor_torque = 0.0;
  Pose2 end;
};

/// The user pushing the simulated walker (no CAN master: the drives stay disabled, so the
/// guidance torque is zero) until arrival or `limit_s` of simulated time.
Outcome walk(const char* map_file, Pose2 start, Pose2 goal, UserBehaviour behaviour,
             std::uint64_t seed, double limit_s = 120.0) {
  const OccupancyMap map = OccupancyMap::load(map_file);
  WalkerSim sim;
  WalkerWorldSim world(sim, map, start, behaviour, UserParams::for_behaviour(behaviour), seed);
  EXPECT_EQ(world.set_goal(goal), RouteStatus::kFound);
  Outcome out;
  const Duration step{1'000'000};
  Duration t{0};
  sim.start(t);
  for (; t.count() < limit_s * 1e9 && !world.user().arrived();) {
    world.step(t += step);
    out.max_motor_torque = std::max(
        {out.max_motor_torque, std::fabs(sim.motor_torque(0)), std::fabs(sim.motor_torque(1))});
    const Pose2& p = world.world().pose;
    if (p.x > 2.0 && p.x < 5.4)
      out.max_lane_offset = std::max(out.max_lane_offset, std::fabs(p.y - 3.7));
  }
  out.arrived = world.user().arrived();
  out.time_s = std::chrono::duration<double>(t).count();
  out.collisions = world.world().collisions;
  out.min_clearance = world.world().min_clearance;
  out.end = world.world().pose;
  return out;
}

constexpr const char* kCrossing = "deploy/maps/crossing_corridors.yaml";
constexpr const char* kDepartment = "deploy/maps/department_floor.yaml";

TEST(SimulatedUser, CompliantUserReachesTheGoalUnguidedOnBothShippedMaps) {
  struct Case {
    const char* map;
    Pose2 start, goal;
  };
  const Case cases[] = {
      {kCrossing, {0.8, 3.7, 0.0}, {3.7, 6.5, M_PI / 2}},      // west arm, turn north
      {kDepartment, {10.0, 7.0, 0.0}, {35.0, 12.0, 0.0}},      // the loop to the hall
      {kDepartment, {7.0, 9.0, M_PI / 2}, {24.0, 17.0, 0.0}},  // west arm, round a corner
  };
  for (const Case& c : cases) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(c.map) + " seed " + std::to_string(seed));
      const Outcome o = walk(c.map, c.start, c.goal, UserBehaviour::kCompliant, seed);
      EXPECT_EQ(o.max_motor_torque, 0.0) << "no guidance in this test";
      EXPECT_TRUE(o.arrived) << "ended at (" << o.end.x << ", " << o.end.y << ") after " << o.time_s
                             << " s";
      EXPECT_EQ(o.collisions, 0U);
      EXPECT_GT(o.min_clearance, 0.05);
      const double straight = std::hypot(c.goal.x - c.start.x, c.goal.y - c.start.y);
      EXPECT_LT(o.time_s, 4.0 * straight / 0.5) << "walking, not wandering";
    }
  }
}

// Route 3 of tools/walker_evaluate starts facing a desk 0.25 m ahead of the walker's front:
// the way out is the tightest left turn, |κ| W/2 > 1, where Eq. U5 must keep both casters
// turned left (a plain atan turned the inner one right, and seeds 2-4 drove into the desk).
TEST(SimulatedUser, LeavesAStartFacingADeskAtFullLockTheRightWay) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Outcome o = walk(kDepartment, {4.0, 12.0, -M_PI / 2}, {20.0, 7.0, 0.0},
                           UserBehaviour::kCompliant, seed);
    EXPECT_TRUE(o.arrived) << "ended at (" << o.end.x << ", " << o.end.y << ")";
    EXPECT_EQ(o.collisions, 0U);
  }
}

TEST(SimulatedUser, CompliantUserWalksALaneOfItsOwn) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Outcome o =
        walk(kCrossing, {0.8, 3.7, 0.0}, {6.6, 3.7, 0.0}, UserBehaviour::kCompliant, seed);
    EXPECT_TRUE(o.arrived);
    EXPECT_GT(o.max_lane_offset, 0.05) << "seed " << seed << ": not the straight reference";
    EXPECT_LT(o.max_lane_offset, 0.5) << "seed " << seed << ": still in its lane";
  }
}

TEST(SimulatedUser, DeviatingUserDriftsAndStillArrives) {
  double compliant = 0.0, deviating = 0.0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Outcome c =
        walk(kCrossing, {0.8, 3.7, 0.0}, {6.6, 3.7, 0.0}, UserBehaviour::kCompliant, seed);
    const Outcome d =
        walk(kCrossing, {0.8, 3.7, 0.0}, {6.6, 3.7, 0.0}, UserBehaviour::kDeviating, seed);
    EXPECT_TRUE(d.arrived) << "seed " << seed;
    EXPECT_EQ(d.collisions, 0U) << "seed " << seed;
    compliant += c.max_lane_offset / 4;
    deviating += d.max_lane_offset / 4;
  }
  EXPECT_GT(deviating, 0.2);
  EXPECT_GT(deviating, 1.5 * compliant);
}

TEST(SimulatedUser, DeviatingUserCutsCorners) {
  // Turning from the west arm into the north arm: the inside corner is at (2.7, 4.7).
  const OccupancyMap map = OccupancyMap::load(kCrossing);
  double closest[2] = {1e9, 1e9};
  for (int b = 0; b < 2; ++b) {
    const UserBehaviour behaviour = b == 0 ? UserBehaviour::kCompliant : UserBehaviour::kDeviating;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SimulatedUser user(behaviour, UserParams::for_behaviour(behaviour), WorldParams{}, seed);
      ASSERT_EQ(user.set_goal(map, {0.8, 3.7, 0.0}, {3.7, 6.6, 0.0}), RouteStatus::kFound);
      for (const Point2& q : user.centre_line())
        closest[b] = std::min(closest[b], std::hypot(q.x - 2.7, q.y - 4.7));
    }
  }
  EXPECT_LT(closest[1], closest[0] - 0.1) << "the deviating user's line hugs the corner";
}

UserObservation pushed(double t, double torque) {
  UserObservation o;
  o.t = t;
  o.pose = {1.5, 3.7, 0.0};
  o.motor_torque[0] = o.motor_torque[1] = torque;
  return o;
}

TEST(SimulatedUser, OpposingUserFightsAPushForAWhileThenGivesIn) {
  // Three users of one seed: the same route, speed and fight length are drawn for each, so
  // they differ only in how they meet the push.
  const OccupancyMap map = OccupancyMap::load(kCrossing);
  const UserParams params = UserParams::for_behaviour(UserBehaviour::kOpposing);
  const auto make = [&](UserBehaviour b) {
    SimulatedUser u(b, UserParams::for_behaviour(b), WorldParams{}, 5);
    EXPECT_EQ(u.set_goal(map, {1.5, 3.7, 0.0}, {6.6, 3.7, 0.0}), RouteStatus::kFound);
    return u;
  };
  SimulatedUser opposing = make(UserBehaviour::kOpposing);
  SimulatedUser compliant = make(UserBehaviour::kCompliant);
  SimulatedUser unpushed = make(UserBehaviour::kCompliant);
  const auto sum = [](const UserAction& a) { return a.hand_torque[0] + a.hand_torque[1]; };
  const double dt = 0.01;
  double t = 0.0;
  for (; t < 1.0; t += dt) {  // no push yet: the opposing user steers as the compliant one
    const double o = sum(opposing.act(pushed(t, 0.0), dt));
    EXPECT_DOUBLE_EQ(o, sum(compliant.act(pushed(t, 0.0), dt)));
    unpushed.act(pushed(t, 0.0), dt);
    ASSERT_EQ(opposing.intent().phase, UserPhase::kWalking);
  }
  // The guidance pushes left (+0.4 N·m on both casters) from t = 1 s.
  double fought = 0.0, gave_in = 0.0;
  for (; t < 1.0 + params.fight_max_s + 2.0; t += dt) {
    const double o = sum(opposing.act(pushed(t, 0.4), dt));
    const double c = sum(compliant.act(pushed(t, 0.4), dt));
    const double free = sum(unpushed.act(pushed(t, 0.0), dt));
    EXPECT_LE(std::fabs(c), std::fabs(free) + 1e-12) << "the compliant user's grip loosens";
    if (t > 1.5 && t < 1.0 + params.fight_min_s) {
      EXPECT_EQ(opposing.intent().phase, UserPhase::kOpposing);
      EXPECT_LT(o, c - 0.6) << "torque against the push, t = " << t;
      EXPECT_LT(o, -0.6);
      fought += dt;
    }
    if (t > 1.5 + params.fight_max_s) {
      EXPECT_EQ(opposing.intent().phase, UserPhase::kWalking) << "it gave in, t = " << t;
      EXPECT_NEAR(o, c, 1e-9) << "and yields as the compliant user does";
      gave_in += dt;
    }
  }
  EXPECT_GT(fought, 1.0);
  EXPECT_GT(gave_in, 0.4);
  // A new goal is a new trip: the opposing user fights the next push again.
  ASSERT_EQ(opposing.set_goal(map, {1.5, 3.7, 0.0}, {6.0, 3.7, 0.0}), RouteStatus::kFound);
  for (const double end = t + 1.0; t < end; t += dt) opposing.act(pushed(t, 0.4), dt);
  EXPECT_EQ(opposing.intent().phase, UserPhase::kOpposing);
}

TEST(SimulatedUser, TakenFarFromTheRoutePlansANewOneFromThere) {
  const OccupancyMap map = OccupancyMap::load(kCrossing);
  SimulatedUser user(UserBehaviour::kCompliant,
                     UserParams::for_behaviour(UserBehaviour::kCompliant), WorldParams{}, 3);
  ASSERT_EQ(user.set_goal(map, {0.8, 3.7, 0.0}, {6.6, 3.7, 0.0}), RouteStatus::kFound);
  UserObservation o;
  o.pose = {1.0, 3.7, 0.0};
  user.act(o, 0.01);
  EXPECT_NEAR(user.route().front().x, 0.8, 1e-12) << "on its route: no new plan";
  o.t = 0.5;
  o.pose = {3.7, 1.2, M_PI / 2};  // carried into the south arm
  user.act(o, 0.01);
  EXPECT_NEAR(user.route().front().x, 3.7, 1e-12) << "a new route from where it stands";
  EXPECT_NEAR(user.route().front().y, 1.2, 1e-12);
  EXPECT_NEAR(user.route().back().x, 6.6, 1e-12);
  o.t = 1.0;
  o.pose = {1.0, 3.7, 0.0};  // carried back west within replan_interval_s: no plan yet
  user.act(o, 0.01);
  EXPECT_NEAR(user.route().front().y, 1.2, 1e-12);
}

TEST(SimulatedUser, IsDeterministicForASeedAndVariesAcrossSeeds) {
  const Pose2 start{10.0, 7.0, 0.0}, goal{20.0, 7.0, 0.0};
  const Outcome a = walk(kDepartment, start, goal, UserBehaviour::kDeviating, 11, 6.0);
  const Outcome b = walk(kDepartment, start, goal, UserBehaviour::kDeviating, 11, 6.0);
  const Outcome c = walk(kDepartment, start, goal, UserBehaviour::kDeviating, 12, 6.0);
  EXPECT_EQ(a.end.x, b.end.x);
  EXPECT_EQ(a.end.y, b.end.y);
  EXPECT_EQ(a.end.theta, b.end.theta);
  EXPECT_NE(a.end.x, c.end.x);
}

TEST(SimulatedUser, ParsesItsBehaviours) {
  EXPECT_EQ(parse_user_behaviour("opposing"), UserBehaviour::kOpposing);
  EXPECT_STREQ(to_string(parse_user_behaviour("deviating")), "deviating");
  EXPECT_THROW(parse_user_behaviour("sleepy"), InvalidArgument);
}

}  // namespace
}  // namespace harc::walker_can_sim
