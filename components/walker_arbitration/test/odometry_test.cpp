#include "harc/walker_arbitration/odometry.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>
#include <harc/walker_can_sim/walker_sim.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "control_test_support.hpp"

using namespace harc::walker_arbitration;
using harc::walker_arbitration::testing::KinematicWalker;

namespace {

constexpr double kCountsPerMetre = 4096.0 / (2.0 * M_PI * 0.1);

TEST(Odometry, StraightLineIsTheMeanOfTheRearWheels) {
  Odometry odo;
  EXPECT_EQ(odo.update({{1000, 2000}, {0.0, 0.0}}, 0.01), OdometryStatus::kFirstReading);
  // 200 counts each: 2π·0.1·200/4096 = 0.0306796 m, no turn.
  EXPECT_EQ(odo.update({{1200, 2200}, {0.0, 0.0}}, 0.01), OdometryStatus::kIntegrated);
  EXPECT_NEAR(odo.pose().x, 2.0 * M_PI * 0.1 * 200.0 / 4096.0, 1e-12);
  EXPECT_NEAR(odo.pose().y, 0.0, 1e-12);
  EXPECT_NEAR(odo.speed(), 3.06796, 1e-4);
  EXPECT_NEAR(odo.yaw_rate(), 0.0, 1e-12);
}

TEST(Odometry, OneStepByHand) {
  // Δs_r = 0.03, Δs_l = 0.02 (in counts, exactly representable below), α = 0.1 both:
  //   Δs = 0.025, Δθ_rear = 0.01/0.55, Δθ_steer = 0.025·2 tan 0.1/(2·0.6), w = 0.5.
  OdometryConfig cfg;
  Odometry odo(cfg, {1.0, 2.0, 0.5});
  odo.update({{0, 0}, {0.1, 0.1}}, 0.01);
  const std::int64_t r = std::llround(0.03 * kCountsPerMetre);
  const std::int64_t l = std::llround(0.02 * kCountsPerMetre);
  odo.update({{r, l}, {0.1, 0.1}}, 0.01);
  const double ds_r = r / kCountsPerMetre, ds_l = l / kCountsPerMetre;
  const double ds = 0.5 * (ds_r + ds_l);
  const double dth = 0.5 * (ds_r - ds_l) / 0.55 + 0.5 * ds * std::tan(0.1) / 0.6;
  EXPECT_NEAR(odo.pose().theta, 0.5 + dth, 1e-12);
  EXPECT_NEAR(odo.pose().x, 1.0 + ds * std::cos(0.5 + dth / 2), 1e-12);
  EXPECT_NEAR(odo.pose().y, 2.0 + ds * std::sin(0.5 + dth / 2), 1e-12);
  EXPECT_NEAR(odo.yaw_rate(), dth / 0.01, 1e-9);
}

TEST(Odometry, HandComputedCircleClosesOnItself) {
  // Both casters at α: the bicycle turns on R = wheelbase / tan α; one lap is 2πR.
  KinematicWalker w;
  w.alpha = {0.4, 0.4};
  const double radius = 0.6 / std::tan(0.4);
  const double lap_time = 2.0 * M_PI * radius / 0.8;
  Odometry odo;
  odo.update(w.reading(), 0.01);
  const int steps = static_cast<int>(std::round(lap_time / 0.01));
  for (int k = 0; k < steps; ++k) {
    w.advance(0.8, lap_time / steps);
    odo.update(w.reading(), lap_time / steps);
  }
  // Back where it started, one full turn later (hand-computed closure), within the counts'
  // rounding (a count is 0.15 mm).
  EXPECT_NEAR(odo.pose().x, 0.0, 0.01);
  EXPECT_NEAR(odo.pose().y, 0.0, 0.01);
  EXPECT_NEAR(odo.pose().theta, 2.0 * M_PI, 0.005);
  // Halfway round it was at (0, 2R).
}

TEST(Odometry, DriftAgainstTheWalkerSimulatorStaysBounded) {
  // The simulator's casters steered by hand torques (drives off), the user walking at
  // 0.9 m/s; truth integrated at the simulator's 1 ms from its own yaw rate, odometry from
  // the rear wheel counts and the caster angles read every 10 ms, as the bridge reports them.
  using harc::Duration;
  harc::walker_can_sim::WalkerSim sim;
  sim.start(Duration(0));
  sim.set_walking_speed(0.9);
  Pose2 truth;
  double counts[2] = {0, 0};
  Odometry odo;
  odo.update({{0, 0}, {sim.angle(0), sim.angle(1)}}, 0.01);
  double travelled = 0;
  for (int ms = 1; ms <= 30000; ++ms) {
    // Short pushes on the handles every 5 s (left, then a shorter right one), the casters
    // held by stiction in between: a slalom that turns left overall.
    const int phase = ms % 5000;
    const double hand = phase < 400 ? 0.07 : (phase >= 2500 && phase < 2800 ? -0.07 : 0.0);
    sim.set_hand_torque(hand, hand);
    sim.tick(Duration(ms * 1'000'000LL));
    const double omega = sim.yaw_rate();
    truth.x += 0.9 * 0.001 * std::cos(truth.theta + 0.5 * omega * 0.001);
    truth.y += 0.9 * 0.001 * std::sin(truth.theta + 0.5 * omega * 0.001);
    truth.theta += omega * 0.001;
    travelled += 0.9 * 0.001;
    for (int i = 0; i < 2; ++i) counts[i] += sim.wheel_speed(i) * 0.001 / (2 * M_PI) * 4096.0;
    if (ms % 10 == 0) {
      const WheelReading r{{std::llround(counts[0]), std::llround(counts[1])},
                           {sim.angle(0), sim.angle(1)}};
      ASSERT_EQ(odo.update(r, 0.01), OdometryStatus::kIntegrated);
    }
  }
  ASSERT_GT(std::fabs(truth.theta), 0.5);  // it really turned
  const double error = std::hypot(odo.pose().x - truth.x, odo.pose().y - truth.y);
  EXPECT_LT(error, 0.01 * travelled) << "after " << travelled << " m";  // < 1 % of distance
  EXPECT_LT(std::fabs(odo.pose().theta - truth.theta), 0.02);
}

TEST(Odometry, FixesBoundTheDriftOfAMiscalibratedWalker) {
  // The odometry believes the rear wheels are 3 % larger than they are and the casters turn
  // 0.02 rad less than they read: dead reckoning alone drifts; fixes of the true pose every
  // second (σ 5 cm, 0.03 rad, noise seeded) keep it within a few σ all the way round.
  OdometryConfig wrong;
  wrong.geometry.wheel_radius = 0.103;
  Odometry fused(wrong), dead(wrong);
  KinematicWalker w;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto reading = [&] {
    WheelReading r = w.reading();
    r.alpha = {w.alpha[0] + 0.02, w.alpha[1] + 0.02};
    return r;
  };
  fused.update(reading(), 0.01);
  dead.update(reading(), 0.01);
  double worst_fused = 0;
  for (int k = 1; k <= 6000; ++k) {  // 60 s at 0.8 m/s, a wide left loop and a slalom
    w.alpha = {0.15 + 0.1 * std::sin(k * 0.002), 0.15 + 0.1 * std::sin(k * 0.002)};
    w.advance(0.8, 0.01);
    fused.update(reading(), 0.01);
    dead.update(reading(), 0.01);
    if (k % 100 == 0) {
      const PoseFix fix{{w.pose.x + 0.05 * noise(rng), w.pose.y + 0.05 * noise(rng),
                         w.pose.theta + 0.03 * noise(rng)},
                        {0.0025, 0, 0, 0, 0.0025, 0, 0, 0, 0.0009}};
      ASSERT_EQ(fused.apply_fix(fix), FixStatus::kApplied) << k;
    }
    worst_fused =
        std::max(worst_fused, std::hypot(fused.pose().x - w.pose.x, fused.pose().y - w.pose.y));
  }
  const double dead_error = std::hypot(dead.pose().x - w.pose.x, dead.pose().y - w.pose.y);
  EXPECT_GT(dead_error, 1.0);    // uncorrected, it is lost
  EXPECT_LT(worst_fused, 0.25);  // corrected, never more than a few σ away
}

TEST(Odometry, BadReadingsAreRefusedAndCounted) {
  Odometry odo;
  odo.update({{0, 0}, {0, 0}}, 0.01);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(odo.update({{10, 10}, {nan, 0}}, 0.01), OdometryStatus::kRefused);
  EXPECT_EQ(odo.update({{10, 10}, {0, 0}}, 0.0), OdometryStatus::kRefused);       // no time
  EXPECT_EQ(odo.update({{100000, 10}, {0, 0}}, 0.01), OdometryStatus::kRefused);  // 15 m jump
  EXPECT_EQ(odo.refused_readings(), 3u);
  EXPECT_DOUBLE_EQ(odo.pose().x, 0.0);
  // The jump moved the origin: the next good reading integrates from there only.
  EXPECT_EQ(odo.update({{100010, 20}, {0, 0}}, 0.01), OdometryStatus::kIntegrated);
  EXPECT_NEAR(odo.pose().x, 10.0 / kCountsPerMetre, 1e-12);
}

TEST(Odometry, CovarianceGrowsWithDistance) {
  Odometry odo;
  const double p0 = odo.covariance()[0];
  KinematicWalker w;
  odo.update(w.reading(), 0.01);
  for (int k = 0; k < 100; ++k) {
    w.advance(1.0, 0.01);
    odo.update(w.reading(), 0.01);
  }
  // 1 m straight: σ_x² grows by σ_d²·1 = 4e-4; σ_y² also picks up the heading's share.
  EXPECT_NEAR(odo.covariance()[0], p0 + 4e-4, 1e-5);
  EXPECT_GT(odo.covariance()[4], p0 + 4e-4);
}

TEST(Odometry, FixIsAKalmanUpdate) {
  Odometry odo({}, {0, 0, 0}, {0.04, 0, 0, 0, 0.04, 0, 0, 0, 0.01});
  // Equal covariances: the estimate moves halfway and the covariance halves.
  PoseFix fix{{0.2, -0.1, 0.1}, {0.04, 0, 0, 0, 0.04, 0, 0, 0, 0.01}};
  EXPECT_EQ(odo.apply_fix(fix), FixStatus::kApplied);
  EXPECT_NEAR(odo.pose().x, 0.1, 1e-12);
  EXPECT_NEAR(odo.pose().y, -0.05, 1e-12);
  EXPECT_NEAR(odo.pose().theta, 0.05, 1e-12);
  EXPECT_NEAR(odo.covariance()[0], 0.02, 1e-12);
  EXPECT_NEAR(odo.covariance()[8], 0.005, 1e-12);
  EXPECT_EQ(odo.applied_fixes(), 1u);
}

TEST(Odometry, FixHeadingWrapsAcrossPi) {
  Odometry odo({}, {0, 0, M_PI - 0.05}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01});
  PoseFix fix{{0, 0, -M_PI + 0.05}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}};
  ASSERT_EQ(odo.apply_fix(fix), FixStatus::kApplied);
  EXPECT_NEAR(odo.pose().theta, M_PI, 1e-12);  // halfway the short way, not through 0
}

TEST(Odometry, BadOrFarFixesAreRefused) {
  Odometry odo;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(odo.apply_fix({{nan, 0, 0}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}}),
            FixStatus::kRefusedCovariance);
  EXPECT_EQ(odo.apply_fix({{0, 0, 0}, {-0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}}),
            FixStatus::kRefusedCovariance);  // not positive definite
  EXPECT_EQ(odo.apply_fix({{0, 0, 0}, {0.01, 0.5, 0, 0, 0.01, 0, 0, 0, 0.01}}),
            FixStatus::kRefusedCovariance);  // not symmetric
  // 5 m away with 10 cm σ on both sides: far outside the gate.
  EXPECT_EQ(odo.apply_fix({{5, 0, 0}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}}),
            FixStatus::kRefusedGate);
  EXPECT_EQ(odo.refused_fixes(), 4u);
  EXPECT_DOUBLE_EQ(odo.pose().x, 0.0);
}

TEST(Odometry, ConfigOutOfRangeThrows) {
  OdometryConfig c;
  c.steering_yaw_weight = 1.5;
  EXPECT_THROW(Odometry{c}, harc::InvalidArgument);
  c = {};
  c.geometry.wheelbase = 0;
  EXPECT_THROW(Odometry{c}, harc::InvalidArgument);
}

}  // namespace
