#include "harc/walker_arbitration/steering_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "harc/walker_arbitration/baseline.hpp"

using namespace harc::walker_arbitration;

namespace {

TEST(Ackermann, StraightAheadIsZero) {
  const WheelPair a = ackermann_angles(0.0, {});
  EXPECT_EQ(a.right, 0.0);
  EXPECT_EQ(a.left, 0.0);
}

TEST(Ackermann, InnerWheelTurnsMoreByTheDigestFormulas) {
  // L = 0.6, W = 0.55, κ = 1 (left turn, R = 1 m): inner (left) atan(0.6/(1 − 0.275)),
  // outer (right) atan(0.6/(1 + 0.275)).
  const WheelPair a = ackermann_angles(1.0, {});
  EXPECT_NEAR(a.left, std::atan(0.6 / 0.725), 1e-12);
  EXPECT_NEAR(a.right, std::atan(0.6 / 1.275), 1e-12);
  EXPECT_GT(a.left, a.right);
  // Mirrored for a right turn: the right wheel is the inner one.
  const WheelPair b = ackermann_angles(-1.0, {});
  EXPECT_NEAR(b.right, -a.left, 1e-12);
  EXPECT_NEAR(b.left, -a.right, 1e-12);
}

TEST(Ackermann, ClampedAtTheStopsAndSafeOnNaN) {
  const WheelPair a = ackermann_angles(50.0, {});  // centre between the casters
  EXPECT_DOUBLE_EQ(a.left, 1.5);
  EXPECT_LE(a.right, 1.5);
  const WheelPair n = ackermann_angles(std::numeric_limits<double>::quiet_NaN(), {});
  EXPECT_EQ(n.left, 0.0);
  EXPECT_EQ(n.right, 0.0);
}

TEST(Ackermann, CurvatureFromYawRateAndSpeed) {
  EXPECT_DOUBLE_EQ(target_curvature(0.4, 0.8, 0.05, 9.0), 0.5);
  EXPECT_DOUBLE_EQ(target_curvature(0.0, 0.01, 0.05, 0.7), 0.7);   // at rest: the path's κ
  EXPECT_DOUBLE_EQ(target_curvature(-0.4, -0.8, 0.05, 9.0), 0.5);  // backwards
}

TEST(SteeringLaw, GainsFollowEq47) {
  const SteeringLawConfig c;
  EXPECT_DOUBLE_EQ(c.wheel.a(0.4), 25 + 15 * 0.4);
  EXPECT_DOUBLE_EQ(c.wheel.b(0.4), 15 + 10 * 0.4);
  EXPECT_DOUBLE_EQ(c.direction.a(0.4), 25);
  EXPECT_DOUBLE_EQ(c.direction.b(0.4), 25);
}

SteeringState hand_state() {
  SteeringState s;
  s.alpha_target = {0.10, 0.12};
  s.alpha_target_rate = {0.05, 0.06};
  s.alpha = {0.08, 0.15};
  s.alpha_rate = {0.10, 0.0};
  s.theta_target = 1.00;
  s.omega_target = 0.20;
  s.theta = 1.03;
  s.omega = 0.25;
  return s;
}

TEST(SteeringLaw, HandComputedEq45To47) {
  SteeringLawConfig c;
  c.direction_gate = DirectionGate::kNone;  // Eq. 4.6 as written
  c.max_torque_nm = 100;                    // the law itself, unclamped, in the thesis's units
  c.gain_scale = 1.0;
  // λ = 0.4 → a = 31, b = 19 (e_α); a_β = b_β = 25.
  // right: e_α = 0.02, ė_α = −0.05 → τ_α = 0.62 − 0.95 = −0.33
  //        e_β = (1.00 + 0.10) − (1.03 + 0.08) = −0.01, ė_β = (0.20 + 0.05) − (0.25 + 0.10)
  //        = −0.10 → τ_β = −0.25 − 2.5 = −2.75;  τ = 0.4·(−0.33) − 2.75 = −2.882
  // left:  e_α = −0.03, ė_α = 0.06 → τ_α = −0.93 + 1.14 = 0.21
  //        e_β = 1.12 − 1.18 = −0.06, ė_β = 0.26 − 0.25 = 0.01 → τ_β = −1.5 + 0.25 = −1.25
  //        τ = 0.084 − 1.25 = −1.166
  const SteeringTorque t = arbitration_torque(hand_state(), 0.4, c);
  EXPECT_FALSE(t.fault);
  EXPECT_FALSE(t.clamped);
  EXPECT_DOUBLE_EQ(t.a, 31.0);
  EXPECT_DOUBLE_EQ(t.b, 19.0);
  EXPECT_NEAR(t.tau_alpha.right, -0.33, 1e-12);
  EXPECT_NEAR(t.tau_beta.right, -2.75, 1e-12);
  EXPECT_NEAR(t.tau.right, -2.882, 1e-12);
  EXPECT_NEAR(t.tau_alpha.left, 0.21, 1e-12);
  EXPECT_NEAR(t.tau_beta.left, -1.25, 1e-12);
  EXPECT_NEAR(t.tau.left, -1.166, 1e-12);
}

TEST(SteeringLaw, GainScaleTurnsThesisUnitsIntoNewtonMetres) {
  // The default scale 0.03 on the hand-computed case: −2.882 · 0.03, −1.166 · 0.03.
  SteeringLawConfig c;
  c.direction_gate = DirectionGate::kNone;
  const SteeringTorque t = arbitration_torque(hand_state(), 0.4, c);
  EXPECT_FALSE(t.clamped);
  EXPECT_NEAR(t.tau.right, -2.882 * 0.03, 1e-12);
  EXPECT_NEAR(t.tau.left, -1.166 * 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(t.a, 31.0);  // the published gains stay in the thesis's units
}

TEST(SteeringLaw, DirectionGateScalesBothTermsByLambda) {
  // The default gate: τ = λ (τ_α + τ_β). By hand from the case above (gain_scale 1):
  // right 0.4 · (−0.33 − 2.75) = −1.232, left 0.4 · (0.21 − 1.25) = −0.416.
  SteeringLawConfig c;
  c.max_torque_nm = 100;
  c.gain_scale = 1.0;
  ASSERT_EQ(c.direction_gate, DirectionGate::kLambda);
  SteeringTorque t = arbitration_torque(hand_state(), 0.4, c);
  EXPECT_NEAR(t.tau.right, -1.232, 1e-12);
  EXPECT_NEAR(t.tau.left, -0.416, 1e-12);
  EXPECT_NEAR(t.tau_beta.right, -2.75, 1e-12);  // τ_β itself is reported before the gate
  // Full confidence: the user steers alone.
  t = arbitration_torque(hand_state(), 0.0, c);
  EXPECT_EQ(t.tau.right, 0.0);
  EXPECT_EQ(t.tau.left, 0.0);
  // No confidence: both terms in full, as Eq. 4.6 at λ = 1.
  const SteeringTorque full = arbitration_torque(hand_state(), 1.0, c);
  c.direction_gate = DirectionGate::kNone;
  const SteeringTorque eq46 = arbitration_torque(hand_state(), 1.0, c);
  EXPECT_DOUBLE_EQ(full.tau.right, eq46.tau.right);
  EXPECT_DOUBLE_EQ(full.tau.left, eq46.tau.left);
}

TEST(SteeringLaw, FullConfidenceLeavesOnlyTheDirectionTerm) {
  SteeringLawConfig c;
  c.direction_gate = DirectionGate::kNone;
  c.max_torque_nm = 100;
  const SteeringTorque t = arbitration_torque(hand_state(), 0.0, c);  // ε = 1
  EXPECT_DOUBLE_EQ(t.a, 25.0);
  EXPECT_DOUBLE_EQ(t.b, 15.0);
  EXPECT_NEAR(t.tau.right, t.tau_beta.right, 1e-12);
  EXPECT_NEAR(t.tau.left, t.tau_beta.left, 1e-12);
}

TEST(SteeringLaw, ClampedBelowTheBridgeLimit) {
  SteeringLawConfig c;
  c.direction_gate = DirectionGate::kNone;
  c.gain_scale = 1.0;
  const SteeringTorque t = arbitration_torque(hand_state(), 0.4, c);
  EXPECT_TRUE(t.clamped);
  EXPECT_DOUBLE_EQ(t.tau.right, -0.7);
  EXPECT_DOUBLE_EQ(t.tau.left, -0.7);
  EXPECT_LT(SteeringLawConfig{}.max_torque_nm, 0.8);  // deploy/walker/walker_can.yaml
}

TEST(SteeringLaw, NonFiniteInputGivesZeroTorqueAndAFault) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    SteeringState s = hand_state();
    s.alpha_rate.left = bad;
    const SteeringTorque t = arbitration_torque(s, 0.4, {});
    EXPECT_TRUE(t.fault);
    EXPECT_EQ(t.tau.right, 0.0);
    EXPECT_EQ(t.tau.left, 0.0);
    const SteeringTorque u = arbitration_torque(hand_state(), bad, {});
    EXPECT_TRUE(u.fault);
    EXPECT_EQ(u.tau.right, 0.0);
  }
}

TEST(SteeringLaw, DirectionErrorWrapsAcrossPi) {
  SteeringState s;
  s.theta_target = M_PI - 0.01;
  s.theta = -M_PI + 0.01;  // 0.02 rad apart, the short way
  const WheelErrors e = wheel_errors(s, true);
  EXPECT_NEAR(e.e_beta, -0.02, 1e-12);
}

TEST(Baseline, HandComputedViscoElasticLaw) {
  BaselineConfig c;
  c.max_torque_nm = 100;
  c.gain_scale = 1.0;
  // d = 0.5 m: σ = 1.5, a = 37.5, b = 37.5; θ*_b = 0.2 − atan(0.5/1.5);
  // τ = −37.5 (0.3 − θ*_b) − 37.5 (0.1 − 0.05)
  BaselineInput in{0.3, 0.1, 0.2, 0.05, 0.5};
  const BaselineTorque t = baseline_torque(in, c);
  const double target = 0.2 - std::atan(0.5 / 1.5);
  EXPECT_DOUBLE_EQ(t.a, 37.5);
  EXPECT_DOUBLE_EQ(t.b, 37.5);
  EXPECT_NEAR(t.heading_target, target, 1e-12);
  EXPECT_NEAR(t.tau.right, -37.5 * (0.3 - target) - 37.5 * 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(t.tau.left, t.tau.right);
}

TEST(Baseline, StiffensWithDeviationUpToItsCap) {
  BaselineConfig c;
  EXPECT_DOUBLE_EQ(baseline_torque({0, 0, 0, 0, 0.0}, c).a, 25.0);
  EXPECT_DOUBLE_EQ(baseline_torque({0, 0, 0, 0, -1.0}, c).a, 50.0);
  EXPECT_DOUBLE_EQ(baseline_torque({0, 0, 0, 0, 10.0}, c).a, 75.0);  // capped at 2 m
  // On the path, heading right of it: the torque turns it left (positive): 0.03·25·0.2.
  EXPECT_NEAR(baseline_torque({-0.2, 0, 0, 0, 0}, c).tau.right, 0.15, 1e-12);
  const BaselineTorque t = baseline_torque({-1.2, 0, 0, 0, 0}, c);
  EXPECT_DOUBLE_EQ(t.tau.right, 0.7);  // 0.9 N·m asked: clamped
  EXPECT_TRUE(t.clamped);
  EXPECT_TRUE(baseline_torque({0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0}, c).fault);
}

}  // namespace
