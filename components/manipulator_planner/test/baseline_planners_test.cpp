// The baselines plan within the limits: rest-to-rest trapezoids reach the goal with every
// joint within its speed and acceleration limit; stop_and_go ignores the person; rrt_current
// goes around a forearm lying across the straight line, keeps its clearance, and waits when
// the person is over the goal.
#include "harc/manipulator_planner/baseline_planners.hpp"

#include "harc/manipulator_planner/time_parameterization.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace mp = harc::manipulator_planner;

namespace {

const std::string kCellDir = HARC_CELL_DIR;

const mp::Cell& cell() {
  static const mp::Cell c = mp::load_cell(kCellDir + "/thesis_cell.yaml");
  return c;
}

const mp::Joints& joints_of(const std::string& name) {
  for (const auto& l : cell().robot_locations)
    if (l.name == name) return l.joints;
  throw std::runtime_error("no location " + name);
}

/// Samples the trajectory every 1 ms: positions within the limits, speeds and accelerations
/// (finite differences) within theirs, start and end as asked, at rest at both ends.
void expect_within_limits(const mp::Trajectory& t, const mp::Joints& start,
                          const mp::Joints& goal) {
  const auto& lim = cell().arm.limits();
  ASSERT_GE(t.knots.size(), 2u);
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_NEAR(t.knots.front().q[j], start[j], 1e-12);
    EXPECT_NEAR(t.knots.back().q[j], goal[j], 1e-12);
    EXPECT_EQ(t.knots.front().qd[j], 0.0);
    EXPECT_EQ(t.knots.back().qd[j], 0.0);
  }
  const double h = 1e-3;
  for (double s = 0; s + h <= t.duration(); s += h) {
    const auto a = t.at(s), b = t.at(s + h);
    ASSERT_TRUE(lim.contains(a.q));
    for (std::size_t j = 0; j < 6; ++j) {
      ASSERT_LE(std::abs(a.qd[j]), lim.max_speed[j] * (1 + 1e-9)) << "joint " << j << " at " << s;
      ASSERT_LE(std::abs(b.qd[j] - a.qd[j]) / h, lim.max_acceleration[j] * (1 + 1e-6))
          << "joint " << j << " at " << s;
    }
  }
}

TEST(TimeParameterization, TrapezoidIsTimeOptimalForTheSlowestJoint) {
  const auto& lim = cell().arm.limits();
  mp::Joints a{}, b{};
  b[0] = 3.0;  // v 3.14, a 1.396: triangle, 2·sqrt(3/1.396) s
  b[1] = 1.0;
  const auto t = mp::rest_to_rest({a, b}, lim);
  EXPECT_NEAR(t.duration(), 2 * std::sqrt(3.0 / lim.max_acceleration[0]), 1e-9);
  expect_within_limits(t, a, b);
  // Long enough to cruise: 12 rad at 3.14 rad/s (cruise) with 1.396 rad/s² ramps.
  mp::Joints c{};
  c[3] = 12.0;
  const auto u = mp::rest_to_rest({a, c}, lim);
  const double v = lim.max_speed[3], acc = lim.max_acceleration[3];
  EXPECT_NEAR(u.duration(), 12.0 / v + v / acc, 1e-9);
  EXPECT_THROW(mp::rest_to_rest({}, lim), harc::InvalidArgument);
}

TEST(StopAndGo, PlansEveryLegOfTheTaskLoopWithinLimits) {
  const mp::CollisionChecker checker(cell());
  mp::StopAndGoPlanner planner(cell(), checker);
  const std::vector<std::pair<std::string, std::string>> legs{{"robot_tray", "robot_output"},
                                                              {"robot_output", "robot_tray"},
                                                              {"robot_tray", "shared_fixture"},
                                                              {"shared_fixture", "robot_tray"}};
  for (const auto& [from, to] : legs) {
    SCOPED_TRACE(from + " -> " + to);
    mp::PlanRequest r;
    r.start = joints_of(from);
    r.goal = joints_of(to);
    const auto result = planner.plan(r);
    ASSERT_EQ(result.status, mp::PlanStatus::kSolved) << result.message;
    expect_within_limits(result.trajectory, r.start, r.goal);
    for (double s = 0; s <= result.trajectory.duration(); s += 0.02)
      ASSERT_GT(checker.distance_to_static(result.trajectory.at(s).q).distance, 0.0);
  }
  mp::PlanRequest out_of_limits;
  out_of_limits.goal[2] = 4.0;  // elbow limit ±π
  EXPECT_EQ(planner.plan(out_of_limits).status, mp::PlanStatus::kInvalidInput);
}

TEST(RrtCurrent, GoesAroundAForearmAcrossTheStraightLineAndKeepsItsClearance) {
  const mp::CollisionChecker checker(cell());
  mp::RrtConfig rc;
  rc.clearance_m = 0.12;  // the forearm ends > 0.12 m from the arm at start and goal
  mp::RrtCurrentPlanner planner(cell(), checker, rc);
  mp::PlanRequest r;
  r.start = joints_of("robot_tray");
  r.goal = joints_of("robot_output");
  r.budget = std::chrono::duration<double>(1.0);
  // A forearm lying across the TCP's straight path, half way.
  const auto straight = mp::rest_to_rest({r.start, r.goal}, cell().arm.limits());
  const Eigen::Vector3d mid =
      cell().arm.tcp_in_world(straight.at(straight.duration() / 2).q).translation();
  mp::HumanOccupancy human;
  human.present = {{mid + Eigen::Vector3d(0, -0.35, 0), mid + Eigen::Vector3d(0, -0.02, 0), 0.05}};
  r.human = &human;
  ASSERT_FALSE(mp::segment_clear(checker, cell().arm.limits(), r.start, r.goal, &human.present,
                                 planner.config().clearance_m));
  const auto result = planner.plan(r);
  ASSERT_EQ(result.status, mp::PlanStatus::kSolved) << result.message;
  expect_within_limits(result.trajectory, r.start, r.goal);
  // The knots are checked at 0.01 rad; between them the arm moves under 1 cm.
  EXPECT_GT(mp::trajectory_clearance(checker, result.trajectory, human.present, 0.0, 0.005),
            planner.config().clearance_m - 0.01);
  EXPECT_GE(result.min_predicted_separation_m, planner.config().clearance_m - 0.01);
  EXPECT_GT(result.planning_time_s, 0.0);

  // A hand over the goal: nothing to plan, wait.
  const Eigen::Vector3d goal_tcp = cell().arm.tcp_in_world(r.goal).translation();
  human.present = {{goal_tcp, goal_tcp, 0.06}};
  EXPECT_EQ(planner.plan(r).status, mp::PlanStatus::kWaitOnly);
}

}  // namespace
