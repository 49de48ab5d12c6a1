// The reactive layer: S_p against a hand computation, the speed scale's ramp, and the
// executor stopping the arm before contact when a hand reaches into its path (the forecast
// was wrong), within the joint limits, then finishing once the hand has gone.
#include "harc/manipulator_planner/speed_separation.hpp"

#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/time_parameterization.hpp"
#include "harc/manipulator_planner/trajectory_executor.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mp = harc::manipulator_planner;

namespace {

const std::string kCellDir = HARC_CELL_DIR;

const mp::Cell& cell() {
  static const mp::Cell c = mp::load_cell(kCellDir + "/thesis_cell.yaml");
  return c;
}

const mp::Location& location(const std::string& name) {
  for (const auto& l : cell().robot_locations)
    if (l.name == name) return l;
  throw std::runtime_error("no location " + name);
}

TEST(SpeedSeparation, ArmAtRestLeavesTheHumanReactionTermAndTheUncertainties) {
  const mp::SsmConfig c;
  const auto s = mp::protective_separation(cell().arm, cell().home, {}, c);
  EXPECT_EQ(s.robot_speed_m_s, 0.0);
  EXPECT_EQ(s.stopping_time_s, 0.0);
  // 1.6 m/s · 0.1 s + C 0 + Z_d 0.05 + Z_r 0.01
  EXPECT_NEAR(s.total_m, 0.16 + 0.05 + 0.01, 1e-12);
}

TEST(SpeedSeparation, ShoulderPanMatchesAHandComputation) {
  // Only joint 1 turns, at ω: every point moves on a circle about joint 1's axis, so the
  // fastest point is the capsule end farthest from that axis, at ω·r.
  const double omega = 0.5;
  mp::Joints qd{};
  qd[0] = omega;
  const mp::Joints q = cell().home;
  const auto& arm = cell().arm;
  const Eigen::Vector3d origin = arm.base_in_world().translation();
  const Eigen::Vector3d axis = arm.base_in_world().linear().col(2);
  double r_max = 0.0;
  for (const auto& c : arm.world_capsules(q))
    for (const Eigen::Vector3d& p : {c.a, c.b}) {
      const Eigen::Vector3d v = p - origin;
      r_max = std::max(r_max, (v - v.dot(axis) * axis).norm());
    }
  const double v_r = omega * r_max;
  const double b = 4.0;  // braking: stopj's 4 rad/s² (above the cell's 80 °/s²)
  const double t_s = omega / b;
  const double expected = 1.6 * (0.1 + t_s) + v_r * 0.1 + v_r * t_s / 2 + 0.0 + 0.05 + 0.01;
  const auto s = mp::protective_separation(arm, q, qd, mp::SsmConfig{});
  EXPECT_NEAR(s.robot_speed_m_s, v_r, 1e-6);
  EXPECT_NEAR(s.stopping_time_s, t_s, 1e-12);
  EXPECT_NEAR(s.human_term_m, 1.6 * (0.1 + t_s), 1e-12);
  EXPECT_NEAR(s.total_m, expected, 1e-6);
  EXPECT_GT(s.total_m, 0.4);  // 0.5 rad/s already asks for twice the at-rest distance
}

TEST(SpeedSeparation, ScaleRampsFromProtectiveToComfort) {
  const mp::SsmConfig c;  // band 0.3 m
  EXPECT_EQ(mp::ssm_speed_scale(0.40, 0.40, c), 0.0);
  EXPECT_EQ(mp::ssm_speed_scale(0.10, 0.40, c), 0.0);
  EXPECT_NEAR(mp::ssm_speed_scale(0.55, 0.40, c), 0.5, 1e-12);
  EXPECT_EQ(mp::ssm_speed_scale(0.71, 0.40, c), 1.0);
  EXPECT_EQ(mp::ssm_speed_scale(std::numeric_limits<double>::infinity(), 0.40, c), 1.0);
  EXPECT_EQ(mp::ssm_speed_scale(std::nan(""), 0.40, c), 0.0);
  mp::SsmConfig bad;
  bad.reaction_time_s = -1;
  EXPECT_THROW(mp::protective_separation(cell().arm, cell().home, {}, bad), harc::InvalidArgument);
}

TEST(SpeedSeparation, TimeScaleSitsOnTheRampOfItsOwnProtectiveDistance) {
  const mp::SsmConfig c;
  const auto& arm = cell().arm;
  const mp::Joints q = cell().home;
  const mp::Joints qd{0.8, -0.6, 1.0, 0.3, 0.2, -0.4};  // the plan's velocity at full speed
  const double a = 1.6 * 0.1 + 0.05 + 0.01;
  const double full = mp::protective_separation(arm, q, qd, c).total_m;
  EXPECT_EQ(mp::ssm_time_scale(arm, q, qd, a, c), 0.0);
  EXPECT_EQ(mp::ssm_time_scale(arm, q, qd, full + c.comfort_band_m, c), 1.0);
  int interior = 0;
  for (double d = a + 0.01; d < full + c.comfort_band_m; d += 0.05) {
    const double sigma = mp::ssm_time_scale(arm, q, qd, d, c);
    mp::Joints scaled{};
    for (std::size_t j = 0; j < 6; ++j) scaled[j] = sigma * qd[j];
    const double sp = mp::protective_separation(arm, q, scaled, c).total_m;
    ASSERT_NEAR(mp::ssm_speed_scale(d, sp, c), sigma, 1e-6) << "d = " << d;
    interior += sigma > 0 && sigma < 1;
  }
  EXPECT_GT(interior, 10);
}

/// A hand (sphere) and forearm reaching from the person's side to `target` at 1.6 m/s, held
/// there for `hold` s, then withdrawn at the same speed.
struct Reach {
  Eigen::Vector3d from, target;
  double start_s, hold_s;
  std::vector<mp::Capsule> at(double t) const {
    const double travel = (target - from).norm() / 1.6;
    double u = 0;
    if (t > start_s) u = std::min(1.0, (t - start_s) / travel);
    if (t > start_s + travel + hold_s)
      u = std::max(0.0, 1.0 - (t - start_s - travel - hold_s) / travel);
    const Eigen::Vector3d hand = from + u * (target - from);
    const Eigen::Vector3d elbow = hand + Eigen::Vector3d(0, -0.3, -0.05);
    return {{hand, hand, 0.055}, {elbow, hand, 0.05}};
  }
};

TEST(TrajectoryExecutor, StopsBeforeContactWhenAHandReachesIntoThePath) {
  const mp::CollisionChecker checker(cell());
  const auto& limits = cell().arm.limits();
  const mp::Joints start = location("robot_tray").joints;
  const mp::Joints goal = location("robot_output").joints;
  const mp::Trajectory plan = mp::rest_to_rest({start, goal}, limits);
  // The hand ends on the TCP's straight path half way, 5 cm above it.
  const Eigen::Vector3d mid = cell().arm.tcp_in_world(plan.at(plan.duration() / 2).q).translation();
  const Reach reach{{mid.x(), 0.35, mid.z() + 0.05}, mid + Eigen::Vector3d(0, 0, 0.05), 0.3, 2.0};

  mp::TrajectoryExecutor ex(cell().arm, mp::SsmConfig{});
  ex.follow(plan);
  const double dt = 0.002;
  double min_sep = std::numeric_limits<double>::infinity();
  double sep_at_first_stop = -1;
  bool finished = false;
  mp::Joints prev_q = start, prev_qd{};
  double worst_speed_ratio = 0, worst_accel_ratio = 0;
  for (int i = 0; i < 20000 && !finished; ++i) {
    const double t = i * dt;
    const auto hand = reach.at(t);
    const double sep = checker.distance_to_human(ex.setpoint(), hand).distance;
    min_sep = std::min(min_sep, sep);
    const auto s = ex.step(dt, sep);
    if (s.ssm_scale == 0.0 && sep_at_first_stop < 0) sep_at_first_stop = sep;
    for (std::size_t j = 0; j < 6; ++j) {
      const double v = (s.q[j] - prev_q[j]) / dt;
      worst_speed_ratio = std::max(worst_speed_ratio, std::abs(v) / limits.max_speed[j]);
      worst_accel_ratio = std::max(
          worst_accel_ratio, std::abs(s.qd[j] - prev_qd[j]) / dt / limits.max_acceleration[j]);
    }
    prev_q = s.q;
    prev_qd = s.qd;
    finished = s.finished;
  }
  EXPECT_TRUE(finished) << "the arm should finish once the hand has gone";
  EXPECT_GT(min_sep, 0.0) << "contact";
  EXPECT_GT(sep_at_first_stop, 0.0);
  EXPECT_GE(ex.counters().protective_stops, 1);
  EXPECT_GE(ex.counters().slowdowns, 1);
  EXPECT_LE(worst_speed_ratio, 1.0 + 1e-6);
  // The executor's own velocity steps stay within the braking deceleration (one step of
  // slack for the finite difference of q'' at the trapezoid's corners).
  EXPECT_LE(worst_accel_ratio, 1.05);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(ex.setpoint()[j], goal[j], 1e-9);
}

TEST(TrajectoryExecutor, WithoutAPersonItFollowsThePlanOnTime) {
  const auto& limits = cell().arm.limits();
  const mp::Trajectory plan =
      mp::rest_to_rest({location("robot_tray").joints, location("robot_output").joints}, limits);
  mp::TrajectoryExecutor ex(cell().arm, mp::SsmConfig{});
  ex.follow(plan);
  const double dt = 0.002;
  int steps = 0;
  while (!ex.step(dt, std::numeric_limits<double>::infinity()).finished) ++steps;
  EXPECT_NEAR((steps + 1) * dt, plan.duration(), 2 * dt);
  EXPECT_EQ(ex.counters().protective_stops, 0);
  EXPECT_EQ(ex.counters().slowdowns, 0);
  EXPECT_THROW(ex.follow(mp::Trajectory{}), harc::InvalidArgument);
}

}  // namespace
