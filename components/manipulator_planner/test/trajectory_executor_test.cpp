// The executor's schedule and continuity: a plan's waits run on the clock (a plan adopted
// late, or slowed by the reactive layer, catches up inside its next wait and never starts a
// motion early), and a plan spliced at a rest knot while the arm moves keeps the commanded
// position and velocity continuous, within the acceleration limits, with no stop.
#include "harc/manipulator_planner/trajectory_executor.hpp"

#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/time_parameterization.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mp = harc::manipulator_planner;
using harc::Time;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const mp::Cell& cell() {
  static const mp::Cell c = mp::load_cell(std::string(HARC_CELL_DIR) + "/shared_table.yaml");
  return c;
}

const mp::Joints& joints_of(const std::string& name) {
  for (const auto& l : cell().robot_locations)
    if (l.name == name) return l.joints;
  throw std::runtime_error("no location " + name);
}

/// Holds `a` for `wait` s, then the rest-to-rest motion to `b`; τ = 0 at `start`.
mp::Trajectory wait_then_move(const mp::Joints& a, const mp::Joints& b, double wait, Time start) {
  mp::Trajectory motion = mp::rest_to_rest({a, b}, cell().arm.limits());
  mp::Trajectory out;
  out.start = start;
  out.knots.push_back({0.0, a, {}});
  for (const auto& k : motion.knots) out.knots.push_back({k.t + wait, k.q, k.qd});
  return out;
}

bool moved(const mp::Joints& q, const mp::Joints& from) {
  for (std::size_t j = 0; j < 6; ++j)
    if (std::abs(q[j] - from[j]) > 1e-9) return true;
  return false;
}

/// Steps until the setpoint leaves `from`; returns the executor's clock then, s after `t0`.
double departure_time(mp::TrajectoryExecutor& ex, const mp::Joints& from, Time t0, double dt) {
  for (int i = 0; i < 10000; ++i) {
    const auto s = ex.step(dt, kInf);
    if (moved(s.q, from)) return harc::to_seconds(ex.clock() - t0);
  }
  return kInf;
}

TEST(TrajectoryExecutorSchedule, AWaitEndsOnTheClockNotAtTheAdoptionPlusTheWait) {
  const mp::Joints& a = joints_of("robot_tray");
  const mp::Joints& b = joints_of("robot_output");
  const Time start = Time::from_seconds(100);
  const double dt = 0.002;
  {  // on time: the motion starts 0.5 s after the start
    mp::TrajectoryExecutor ex(cell().arm, mp::SsmConfig{});
    ex.follow(wait_then_move(a, b, 0.5, start), start);
    EXPECT_NEAR(departure_time(ex, a, start, dt), 0.5, 2 * dt);
  }
  {  // adopted 0.3 s late: still at 0.5 s after the start (the wait is 0.2 s shorter)
    mp::TrajectoryExecutor ex(cell().arm, mp::SsmConfig{});
    const Time late = start + harc::from_seconds(0.3);
    ex.follow(wait_then_move(a, b, 0.5, start), late);
    EXPECT_NEAR(departure_time(ex, a, start, dt), 0.5, 2 * dt);
    EXPECT_LT(ex.schedule_lag_s(), 2 * dt);
  }
  {  // adopted 0.8 s late, after the wait's end: starts at once (never jumps), lag reported
    mp::TrajectoryExecutor ex(cell().arm, mp::SsmConfig{});
    const Time late = start + harc::from_seconds(0.8);
    ex.follow(wait_then_move(a, b, 0.5, start), late);
    EXPECT_NEAR(departure_time(ex, a, start, dt), 0.8, 3 * dt);
    EXPECT_NEAR(ex.schedule_lag_s(), 0.3, 2 * dt);
  }
}

TEST(TrajectoryExecutorSchedule, AMotionSlowedBySsmCatchesUpInTheNextWait) {
  // tray → output, wait 1 s, output → tray. The first motion runs at σ ≤ 0.5 part of the
  // way (a person within the ramp), so the arm reaches the output late; the return must
  // still start on schedule when the lag is shorter than the wait.
  const mp::Joints& a = joints_of("robot_tray");
  const mp::Joints& b = joints_of("robot_output");
  const mp::JointLimits& limits = cell().arm.limits();
  const mp::Trajectory there = mp::rest_to_rest({a, b}, limits);
  const mp::Trajectory back = mp::rest_to_rest({b, a}, limits);
  mp::Trajectory plan;
  plan.start = Time::from_seconds(5);
  plan.knots = there.knots;
  const double wait = 1.0, back_at = there.duration() + wait;
  for (const auto& k : back.knots) plan.knots.push_back({k.t + back_at, k.q, k.qd});
  mp::TrajectoryExecutor ex(cell().arm, mp::SsmConfig{});
  ex.follow(plan, plan.start);
  const double dt = 0.002;
  double departed = kInf;
  bool arrived = false;
  for (int i = 0; i < 20000 && !std::isfinite(departed); ++i) {
    const double t = harc::to_seconds(ex.clock() - plan.start);
    // A slow-down for the first 1.5 s: max_scale 0.5.
    const auto s = ex.step(dt, kInf, t < 1.5 ? 0.5 : 1.0);
    if (!arrived && !moved(s.q, b)) arrived = true;
    if (arrived && moved(s.q, b)) departed = harc::to_seconds(ex.clock() - plan.start);
  }
  ASSERT_TRUE(arrived);
  EXPECT_NEAR(departed, back_at, 4 * dt) << "the return starts on the plan's clock";
  EXPECT_LT(ex.schedule_lag_s(), 4 * dt);
}

TEST(TrajectoryExecutorSplice, AReplanFromMotionKeepsTheVelocityContinuous) {
  // tray → shared fixture → output as two rest-to-rest edges; while on the first edge, the
  // rest of the plan is replaced at the fixture (the next rest knot) by fixture → home.
  const mp::JointLimits& limits = cell().arm.limits();
  const mp::Joints& a = joints_of("robot_tray");
  const mp::Joints& m = joints_of("shared_fixture");
  const mp::Joints& b = joints_of("robot_output");
  const mp::Trajectory plan = mp::rest_to_rest({a, m, b}, limits, Time::from_seconds(1));
  double junction = -1;
  for (const auto& k : plan.knots)
    if (k.t > 0 && !moved(k.q, m)) junction = k.t;
  ASSERT_GT(junction, 0.0);
  mp::TrajectoryExecutor ex(cell().arm, mp::SsmConfig{});
  ex.follow(plan, plan.start);
  const double dt = 0.002;
  mp::Joints prev_qd{};
  double worst_accel_ratio = 0, min_speed_before_junction = kInf;
  bool spliced = false;
  mp::Trajectory continuation;
  for (int i = 0; i < 20000; ++i) {
    if (!spliced && ex.progress_s() > 0.4 * junction) {
      continuation =
          mp::rest_to_rest({m, cell().home}, limits, plan.start + harc::from_seconds(junction));
      EXPECT_THROW(ex.splice(ex.progress_s() - 0.1, continuation), harc::InvalidArgument)
          << "a junction behind the arm";
      mp::Trajectory wrong = continuation;
      wrong.knots.front().q[0] += 0.01;
      EXPECT_THROW(ex.splice(junction, wrong), harc::InvalidArgument) << "not at the junction";
      ex.splice(junction, continuation);
      spliced = true;
    }
    const auto s = ex.step(dt, kInf);
    for (std::size_t j = 0; j < 6; ++j)
      worst_accel_ratio = std::max(
          worst_accel_ratio, std::abs(s.qd[j] - prev_qd[j]) / dt / limits.max_acceleration[j]);
    prev_qd = s.qd;
    if (spliced && ex.progress_s() < junction - 0.2 && ex.progress_s() > 0.5 * junction) {
      double speed = 0;
      for (double v : s.qd) speed = std::max(speed, std::abs(v));
      min_speed_before_junction = std::min(min_speed_before_junction, speed);
    }
    if (s.finished) break;
  }
  ASSERT_TRUE(spliced);
  EXPECT_FALSE(ex.following());
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(ex.setpoint()[j], cell().home[j], 1e-9);
  // One step of slack for q'' at the trapezoid's corners, as in the SSM executor test.
  EXPECT_LE(worst_accel_ratio, 1.05) << "a velocity jump at the splice";
  EXPECT_GT(min_speed_before_junction, 0.05) << "the arm must not stop for the re-plan";
  EXPECT_EQ(ex.counters().protective_stops, 0);
}

}  // namespace
