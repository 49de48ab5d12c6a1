#include "harc/walker_can_sim/walker_world.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "harc/walker_can_sim/walker_sim.hpp"
#include "harc/walker_can_sim/walker_world_sim.hpp"
#include "test_maps.hpp"

namespace harc::walker_can_sim {
namespace {

using walker_arbitration::MapGeometry;

TEST(WalkerKinematics, StraightLineByHand) {
  const Pose2 p = integrate_arc({1.0, 2.0, 0.3}, 0.5, 0.0, 2.0);
  EXPECT_NEAR(p.x, 1.0 + std::cos(0.3), 1e-12);
  EXPECT_NEAR(p.y, 2.0 + std::sin(0.3), 1e-12);
  EXPECT_NEAR(p.theta, 0.3, 1e-12);
}

TEST(WalkerKinematics, HalfCircleByHand) {
  // v = 0.5 m/s, ω = 0.5 rad/s: radius 1 m about (0, 1); after 2π s, the far side heading back.
  const Pose2 p = integrate_arc({0.0, 0.0, 0.0}, 0.5, 0.5, 2.0 * M_PI);
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0, 1e-12);
  EXPECT_NEAR(std::fabs(p.theta), M_PI, 1e-12);
}

TEST(WalkerKinematics, CastersSetTheTurnAsTheEncodersReport) {
  // tan α = 0.6 on both casters with L = 0.6 m: ω = v, a 1 m radius; a quarter circle in
  // 1 ms steps of step_world ends at (1, 1) heading π/2.
  EXPECT_DOUBLE_EQ(bicycle_yaw_rate(0.5, std::atan(0.6), std::atan(0.6), 0.6), 0.5);
  const OccupancyMap map = testing::room(10, 10);
  WorldParams params;
  WorldState s = initial_world_state(map, params, {4.0, 4.0, 0.0});
  const double omega = bicycle_yaw_rate(0.5, std::atan(0.6), std::atan(0.6), params.wheelbase);
  const int steps = 3142;  // about 1 ms each
  const double dt = M_PI / 2 / 0.5 / steps;
  for (int i = 0; i < steps; ++i) s = step_world(map, params, s, 0.5, omega, dt);
  EXPECT_NEAR(s.pose.x, 5.0, 1e-6);
  EXPECT_NEAR(s.pose.y, 5.0, 1e-6);
  EXPECT_NEAR(s.pose.theta, M_PI / 2, 1e-6);
  EXPECT_NEAR(s.path_length, M_PI / 2, 1e-6);
  EXPECT_EQ(s.collisions, 0U);
}

TEST(WalkerWorld, TheEncodersAndCastersDeadReckonTheTruthPose) {
  // What the bridge reads — rear wheel speeds and caster angles — integrated with W1/W2 gives
  // the world's pose: one geometry for both. 34 s of a user walking the department's loop.
  const OccupancyMap map = OccupancyMap::load("deploy/maps/department_floor.yaml");
  WalkerSim sim;
  const WalkerSimParams& p = sim.params();
  WalkerWorldSim world(sim, map, {10.0, 7.0, 0.0}, UserBehaviour::kCompliant,
                       UserParams::for_behaviour(UserBehaviour::kCompliant), 4);
  ASSERT_EQ(world.set_goal({35.0, 12.0, 0.0}), RouteStatus::kFound);
  Pose2 reckoned = world.world().pose;
  Duration t{0};
  const Duration ms{1'000'000};
  double worst_yaw_mismatch = 0.0;
  while (!world.user().arrived() && t < Duration(std::chrono::seconds(60))) {
    world.step(t += ms);
    const double v = p.wheel_radius * (sim.wheel_speed(0) + sim.wheel_speed(1)) / 2.0;
    const double omega = bicycle_yaw_rate(v, sim.angle(0), sim.angle(1), p.wheelbase);
    const double omega_rear = p.wheel_radius * (sim.wheel_speed(0) - sim.wheel_speed(1)) / p.track;
    worst_yaw_mismatch = std::max(worst_yaw_mismatch, std::fabs(omega - omega_rear));
    reckoned = integrate_arc(reckoned, v, omega, 1e-3);
  }
  ASSERT_TRUE(world.user().arrived());
  const Pose2& truth = world.world().pose;
  EXPECT_GT(world.world().path_length, 25.0);
  EXPECT_NEAR(reckoned.x, truth.x, 1e-6);
  EXPECT_NEAR(reckoned.y, truth.y, 1e-6);
  EXPECT_NEAR(walker_arbitration::wrap_angle(reckoned.theta - truth.theta), 0.0, 1e-6);
  EXPECT_LT(worst_yaw_mismatch, 1e-9) << "the rear wheels' difference turns the walker as W1";
}

TEST(WalkerWorld, StopsAtTheWallAndCountsOneCollisionPerContact) {
  // A wall at x = 5 m; the walker faces it from x = 2 m (its nose reaches 0.85 m ahead).
  const OccupancyMap map = testing::room(10, 6, {{5.0, 0.0, 5.5, 6.0}});
  WalkerSim sim;
  WalkerWorld world(map, WorldParams{}, {2.0, 3.0, 0.0});
  sim.attach_body(&world);
  sim.set_walking_speed(0.5);
  Duration t{0};
  const Duration ms{1'000'000};
  for (int i = 0; i < 10'000; ++i) sim.tick(t += ms);  // 10 s at 0.5 m/s: 5 m asked for
  const WorldState& s = world.state();
  EXPECT_EQ(s.collisions, 1U) << "one contact episode, however many steps it lasted";
  EXPECT_TRUE(s.in_contact);
  EXPECT_LT(s.pose.x + 0.55 + 0.3, 5.0 + 1e-9) << "the footprint never enters the wall";
  EXPECT_GT(s.pose.x + 0.55 + 0.3, 5.0 - 0.1) << "it got to the wall";
  EXPECT_EQ(sim.travelled_speed(), 0.0);
  EXPECT_EQ(sim.wheel_speed(0), 0.0) << "the wheels stop with the walker";
  EXPECT_GE(s.min_clearance, 0.0);
  EXPECT_LT(s.min_clearance, 0.05);
  EXPECT_LT(s.path_length, 3.0);
  // Back off: the episode ends; push again: a second one.
  sim.set_walking_speed(-0.3);
  for (int i = 0; i < 1000; ++i) sim.tick(t += ms);
  EXPECT_FALSE(world.state().in_contact);
  EXPECT_LT(sim.wheel_speed(0), 0.0);
  sim.set_walking_speed(0.5);
  for (int i = 0; i < 2000; ++i) sim.tick(t += ms);
  EXPECT_EQ(world.state().collisions, 2U);
  sim.attach_body(nullptr);
}

TEST(WalkerWorld, LargeStepsDoNotTunnelThroughAThinWall) {
  const OccupancyMap map = testing::room(10, 6, {{5.0, 0.0, 5.1, 6.0}});
  const WorldParams params;
  WorldState s = initial_world_state(map, params, {2.0, 3.0, 0.0});
  s = step_world(map, params, s, 1.0, 0.0, 5.0);  // one 5 m step across the wall
  EXPECT_EQ(s.collisions, 1U);
  EXPECT_LT(s.pose.x, 5.0 - 0.85 + 1e-9);
  EXPECT_GT(s.v, 0.0);
  EXPECT_LT(s.v, 1.0);
}

TEST(WalkerWorld, FlagsTheDangerousCells) {
  MapGeometry g;
  g.resolution = 0.05;
  g.width = g.height = 100;
  std::vector<walker_arbitration::CellState> cells(100 * 100, walker_arbitration::CellState::kFree);
  std::vector<std::uint8_t> danger(100 * 100, 0);
  for (int y = 0; y < 100; ++y)
    for (int x = 70; x < 100; ++x) danger[y * 100 + x] = 1;  // x ≥ 3.5 m
  const OccupancyMap map(g, cells, danger);
  const WorldParams params;
  EXPECT_FALSE(initial_world_state(map, params, {2.0, 2.5, 0.0}).inside_dangerous);
  EXPECT_TRUE(initial_world_state(map, params, {3.0, 2.5, 0.0}).inside_dangerous)
      << "the front circle at 3.55 m is over the stairs";
}

TEST(WalkerWorld, RejectsNonFiniteInputs) {
  const OccupancyMap map = testing::room(4, 4);
  const WorldParams params;
  const WorldState s = initial_world_state(map, params, {2.0, 2.0, 0.0});
  EXPECT_THROW(step_world(map, params, s, std::nan(""), 0.0, 0.01), InvalidArgument);
  EXPECT_THROW(step_world(map, params, s, 0.1, INFINITY, 0.01), InvalidArgument);
  EXPECT_THROW(step_world(map, params, s, 0.1, 0.0, -1.0), InvalidArgument);
}

}  // namespace
}  // namespace harc::walker_can_sim
