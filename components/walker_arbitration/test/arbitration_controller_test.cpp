#include "harc/walker_arbitration/arbitration_controller.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "closed_loop_support.hpp"
#include "control_test_support.hpp"

using namespace harc::walker_arbitration;
using harc::Time;
using harc::walker_arbitration::testing::close_the_loop;
using harc::walker_arbitration::testing::FakeClassifier;
using harc::walker_arbitration::testing::KinematicWalker;
using harc::walker_arbitration::testing::LoopStats;

namespace {

ClothoidSpline straight(double length) {
  return ClothoidSpline({Clothoid({0, 0, 0}, 0.0, 0.0, length)});
}

/// The thesis's law literally: ε = p(reference class), unfiltered, τ = λ τ_α + τ_β.
ControllerConfig thesis_config() {
  ControllerConfig cfg;
  cfg.confidence = ConfidenceSource::kReferenceClass;
  cfg.epsilon_time_constant_s = 0.0;
  cfg.law.direction_gate = DirectionGate::kNone;
  return cfg;
}

/// Drives the controller at 100 Hz from a kinematic walker.
struct Rig {
  FakeClassifier classifier;
  KinematicWalker walker;
  std::unique_ptr<ArbitrationController> controller;
  double t = 0.0;

  explicit Rig(ControllerConfig config = {}, std::shared_ptr<const BehaviourGrid> grid = nullptr,
               std::shared_ptr<const OccupancyMap> map = nullptr, Pose2 start = {}) {
    walker.pose = start;
    controller = std::make_unique<ArbitrationController>(config, classifier, grid, map, start);
  }
  ControllerInput input() const { return {Time::from_seconds(t), walker.reading(), {0.0, 0.0}}; }
  ControllerOutput step(double v) {
    walker.advance(v, 0.01);
    t += 0.01;
    return controller->step(input(), Time::from_seconds(t + 0.002));
  }
};

TEST(Controller, AccelerationIsTheLowPassedChangeOfOdometrySpeed) {
  // Steady 0.8 m/s, then braking at 0.5 m/s²: the clearance guard's Eq. C4 needs a, from
  // encoder counts (quantised: the low-pass, T = 0.2 s, keeps it within a few 0.1 m/s²).
  Rig rig;
  double v = 0.8;
  for (int k = 0; k < 100; ++k) rig.step(v);
  EXPECT_NEAR(rig.step(v).accel, 0.0, 0.1);
  ControllerOutput o;
  for (int k = 0; k < 100; ++k) o = rig.step(v -= 0.005);
  EXPECT_NEAR(o.accel, -0.5, 0.1);
  EXPECT_LE(std::fabs(o.accel), kMaxAccel);
}

TEST(Controller, StaleWheelStateGivesNoCommand) {
  Rig rig;
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(straight(10));
  ControllerOutput out = rig.controller->step(rig.input(), Time::from_seconds(0.049));
  EXPECT_TRUE(out.command);
  out = rig.controller->step(rig.input(), Time::from_seconds(0.051));  // 51 ms old
  EXPECT_FALSE(out.command);
  EXPECT_TRUE(out.stale);
  EXPECT_EQ(out.torque.right, 0.0);
  out = rig.controller->step(rig.input(), Time::from_seconds(-0.2));  // from the future
  EXPECT_FALSE(out.command);
  EXPECT_EQ(rig.controller->counters().stale, 2u);
}

TEST(Controller, NonFiniteWheelStateGivesZeroTorqueAndACountedFault) {
  Rig rig;
  rig.controller->set_mode(ControlMode::kBaseline);
  rig.controller->set_reference(straight(10));
  ControllerInput in = rig.input();
  in.alpha_rate[1] = std::numeric_limits<double>::infinity();
  ControllerOutput out = rig.controller->step(in, Time::from_seconds(0.001));
  EXPECT_TRUE(out.command);
  EXPECT_TRUE(out.fault);
  EXPECT_EQ(out.torque.right, 0.0);
  EXPECT_EQ(out.torque.left, 0.0);
  in = rig.input();
  in.wheels.alpha[0] = std::numeric_limits<double>::quiet_NaN();
  out = rig.controller->step(in, Time::from_seconds(0.001));
  EXPECT_TRUE(out.fault);
  EXPECT_EQ(out.torque.left, 0.0);
  EXPECT_EQ(rig.controller->counters().faults, 2u);
  EXPECT_TRUE(std::isfinite(out.pose.x));
}

TEST(Controller, PassiveModeAndNoReferenceGiveZeroTorque) {
  Rig rig(thesis_config(), nullptr, nullptr, {0, 0.5, 0.3});  // off the path and heading away
  rig.walker.alpha = {0.2, 0.2};
  ControllerOutput out = rig.step(0.8);
  EXPECT_TRUE(out.command);
  EXPECT_EQ(out.torque.right, 0.0);
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  out = rig.step(0.8);
  EXPECT_TRUE(out.no_reference);
  EXPECT_EQ(out.torque.right, 0.0);
  rig.controller->set_reference(straight(10));
  out = rig.step(0.8);
  EXPECT_NE(out.torque.right, 0.0);  // now it guides
}

TEST(Controller, BehaviourMapStepIsEq45To47OfItsOwnState) {
  ControllerConfig cfg = thesis_config();
  cfg.law.max_torque_nm = 100.0;  // compare the law unclamped
  Rig rig(cfg, nullptr, nullptr, {0, 0.2, 0.1});
  // Without a grid the reference class is the argmax for the path's own segment (left) and
  // ε the probability of that class for the walked segment: both from this classifier.
  rig.classifier.fixed = std::array<double, 3>{0.6, 0.3, 0.1};
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(ClothoidSpline({Clothoid({0, 0, 0}, 0.4, 0.0, 15.0)}));
  ControllerOutput out;
  for (int k = 0; k < 200; ++k) out = rig.step(0.8);  // 1.6 m: a segment is travelled
  ASSERT_EQ(out.reference_class.maneuver, Maneuver::kLeft);
  EXPECT_FALSE(out.reference_class.from_grid);
  EXPECT_DOUBLE_EQ(out.epsilon, 0.6);
  EXPECT_DOUBLE_EQ(out.lambda, 0.4);
  EXPECT_DOUBLE_EQ(out.gain_a, 25 + 15 * 0.4);
  EXPECT_DOUBLE_EQ(out.gain_b, 15 + 10 * 0.4);
  // ω* = v κ*, α* by Ackermann from ω*/v, torque by Eq. 4.5–4.6 from the published state
  // (the α* rate is zero: constant curvature at constant speed).
  EXPECT_NEAR(out.omega_target, out.v * 0.4, 1e-12);
  const WheelPair target = ackermann_angles(0.4, {});
  EXPECT_NEAR(out.alpha_target.left, target.left, 1e-9);
  const double e_alpha = target.left - 0.0;
  const double e_beta = wrap_angle(out.reference.theta + target.left - out.pose.theta);
  const double de_beta = out.omega_target - out.omega;
  const double tau_alpha = 0.03 * (out.gain_a * e_alpha + out.gain_b * 0.0);
  const double tau_beta = 0.03 * (25 * e_beta + 25 * de_beta);
  EXPECT_NEAR(out.torque.left, 0.4 * tau_alpha + tau_beta, 1e-9);
  EXPECT_GT(std::fabs(out.torque.left), 0.01);  // a real pull, not a trivial zero
}

TEST(Controller, GridCellsGiveTheReferenceClass) {
  auto grid = std::make_shared<BehaviourGrid>();
  grid->width = 20;
  grid->height = 4;
  grid->origin = {0, -2};
  grid->cells.resize(80);
  for (int ix = 0; ix < 20; ++ix)
    grid->cells[static_cast<std::size_t>(2 * 20 + ix)] = {{Maneuver::kRight, 0.05}};
  Rig rig(thesis_config(), grid);
  rig.classifier.fixed = std::array<double, 3>{0.2, 0.7, 0.1};
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(straight(15));
  ControllerOutput out;
  for (int k = 0; k < 200; ++k) out = rig.step(0.8);
  EXPECT_TRUE(out.reference_class.from_grid);
  EXPECT_EQ(out.reference_class.maneuver, Maneuver::kRight);
  EXPECT_DOUBLE_EQ(out.epsilon, 0.7);
  EXPECT_EQ(out.cell_x, 1);
  EXPECT_EQ(out.cell_y, 2);
}

TEST(Controller, DirectionTermCanSteerTowardsTheCellsHeading) {
  // The cells' entries say people head 0.2 rad left of the path here; the walker heads along
  // the path. kPath: no direction error; kCell: e_β = 0.2 rad, a pull to the left.
  auto grid = std::make_shared<BehaviourGrid>();
  grid->width = 20;
  grid->height = 4;
  grid->origin = {0, -2};
  grid->cells.assign(80, {{Maneuver::kStraight, 0.2}});
  ControllerOutput out[2];
  for (int i = 0; i < 2; ++i) {
    ControllerConfig cfg = thesis_config();
    cfg.direction_reference = i == 0 ? DirectionReference::kPath : DirectionReference::kCell;
    Rig rig(cfg, grid);
    rig.classifier.fixed = std::array<double, 3>{0.0, 0.0, 1.0};  // ε = 1: only τ_β
    rig.controller->set_mode(ControlMode::kBehaviourMap);
    rig.controller->set_reference(straight(15));
    for (int k = 0; k < 150; ++k) out[i] = rig.step(0.8);
    ASSERT_TRUE(out[i].reference_class.from_grid);
    ASSERT_DOUBLE_EQ(out[i].lambda, 0.0);
  }
  EXPECT_NEAR(out[0].torque.left, 0.0, 1e-6);
  // 0.03 · 25 · (0.2 − 0) from e_β, the rate terms zero on a straight walk.
  EXPECT_NEAR(out[1].torque.left, 0.03 * 25 * 0.2, 1e-3);
  EXPECT_NEAR(out[1].torque.right, out[1].torque.left, 1e-9);
}

/// A 20 × 4 grid of 1 m cells from (0, −2), every cell holding `entries`.
std::shared_ptr<BehaviourGrid> uniform_grid(std::vector<BehaviourEntry> entries) {
  auto grid = std::make_shared<BehaviourGrid>();
  grid->width = 20;
  grid->height = 4;
  grid->origin = {0, -2};
  grid->cells.assign(80, entries);
  return grid;
}

TEST(Controller, ConfidenceIsTheProbabilityOfWhatPeopleDoAround) {
  // People here go straight or turn left, heading along x. The walked segment: p = (0.6 left,
  // 0.1 right, 0.3 straight). The thesis's ε = p(reference class straight) = 0.3; the
  // neighbourhood's ε = p(left) + p(straight) = 0.9.
  ControllerConfig cfg;
  cfg.epsilon_time_constant_s = 0.0;
  ControllerOutput out[2];
  for (int i = 0; i < 2; ++i) {
    cfg.confidence = i == 0 ? ConfidenceSource::kReferenceClass : ConfidenceSource::kNeighbourhood;
    Rig rig(cfg, uniform_grid({{Maneuver::kStraight, 0.0}, {Maneuver::kLeft, 0.3}}));
    rig.classifier.fixed = std::array<double, 3>{0.6, 0.1, 0.3};
    rig.controller->set_mode(ControlMode::kBehaviourMap);
    rig.controller->set_reference(straight(15));
    for (int k = 0; k < 200; ++k) out[i] = rig.step(0.8);
    ASSERT_EQ(out[i].reference_class.maneuver, Maneuver::kStraight);
  }
  EXPECT_NEAR(out[0].epsilon, 0.3, 1e-12);
  EXPECT_NEAR(out[1].epsilon, 0.9, 1e-12);
  EXPECT_NEAR(out[1].lambda, 0.1, 1e-12);
}

TEST(Controller, NobodyWalkingThisWayGivesFullAuthority) {
  // The only entries are of people walking the other way: this direction is not normal here
  // (ε = 0, λ = 1) even though the classifier is sure of "straight". The reference class falls
  // back to the path's own (no entry within 45° of θ*).
  ControllerConfig cfg;
  cfg.epsilon_time_constant_s = 0.0;
  Rig rig(cfg, uniform_grid({{Maneuver::kStraight, M_PI}}));
  rig.classifier.fixed = std::array<double, 3>{0.0, 0.0, 1.0};
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(straight(15));
  ControllerOutput out;
  for (int k = 0; k < 200; ++k) out = rig.step(0.8);
  EXPECT_FALSE(out.reference_class.from_grid);
  EXPECT_EQ(out.epsilon_raw, 0.0);
  EXPECT_EQ(out.lambda, 1.0);
}

TEST(Controller, EpsilonIsLowPassed) {
  // ε = 1 until a segment is travelled (step 138 at 0.8 m/s), then the classifier's 0.3 for
  // "straight": the filtered ε decays as 0.3 + 0.7 e^(−t/T), T = 0.5 s.
  ControllerConfig cfg;
  cfg.confidence = ConfidenceSource::kReferenceClass;
  Rig rig(cfg, uniform_grid({{Maneuver::kStraight, 0.0}}));
  rig.classifier.fixed = std::array<double, 3>{0.6, 0.1, 0.3};
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(straight(15));
  int first = -1;
  ControllerOutput out;
  for (int k = 0; k < 400; ++k) {
    out = rig.step(0.8);
    if (first < 0 && out.epsilon_raw < 1.0) first = k;
    if (first >= 0 && k == first + 50) {  // 0.5 s = T after the first classified step (incl.)
      EXPECT_NEAR(out.epsilon, 0.3 + 0.7 * std::exp(-51 * 0.01 / 0.5), 1e-9);
    }
  }
  ASSERT_GT(first, 100);
  EXPECT_NEAR(out.epsilon, 0.3 + 0.7 * std::exp(-(400 - first) * 0.01 / 0.5), 1e-9);
  EXPECT_LT(out.epsilon, 0.31);  // after ~2.6 s, five time constants
}

TEST(Controller, NoAuthorityBeforeASegmentIsTravelled) {
  Rig rig;
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(straight(10));
  const ControllerOutput out = rig.step(0.8);
  EXPECT_EQ(out.epsilon, 1.0);
  EXPECT_EQ(out.lambda, 0.0);
  EXPECT_EQ(rig.classifier.calls, 1);  // only the reference path's own segment
}

TEST(Controller, ThePathsOwnClassIsClassifiedOncePerTenthOfAMetre) {
  Rig rig;
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(straight(10));
  for (int k = 0; k < 125; ++k) rig.step(0.8);  // 1.0 m, short of a walked segment
  EXPECT_GE(rig.classifier.calls, 10);
  EXPECT_LE(rig.classifier.calls, 11);  // not 125: one per δs of reference
}

TEST(Controller, BaselinePullsBackHarderWhenFurtherOff) {
  ControllerConfig cfg;
  cfg.baseline.max_torque_nm = 100.0;
  Rig near(cfg, nullptr, nullptr, {0, 0.2, 0.0});
  Rig far(cfg, nullptr, nullptr, {0, 1.0, 0.0});
  for (Rig* r : {&near, &far}) {
    r->controller->set_mode(ControlMode::kBaseline);
    r->controller->set_reference(straight(10));
  }
  const ControllerOutput a = near.step(0.8), b = far.step(0.8);
  EXPECT_LT(a.torque.right, 0.0);  // left of the path: steer right
  EXPECT_DOUBLE_EQ(a.torque.right, a.torque.left);
  EXPECT_NEAR(a.gain_a, 25 * (1 + a.lateral), 1e-9);
  EXPECT_NEAR(b.gain_a, 25 * (1 + b.lateral), 1e-9);
  EXPECT_LT(b.torque.right, a.torque.right);
}

TEST(Controller, ReachingTheGoalStopsGuidance) {
  Rig rig({}, nullptr, nullptr, {9.8, 0.05, 0.0});
  rig.controller->set_mode(ControlMode::kBaseline);
  rig.controller->set_reference(straight(10));
  const ControllerOutput out = rig.step(0.5);
  EXPECT_TRUE(out.at_goal);
  EXPECT_EQ(out.torque.right, 0.0);
}

TEST(Controller, ObstacleOnTheReferenceGivesADetour) {
  Rig rig;
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(straight(12));
  rig.controller->set_obstacles({{{5.0, 0.0}, 0.3}});
  const ControllerOutput out = rig.step(0.8);
  EXPECT_TRUE(out.detour_active);
  EXPECT_EQ(rig.controller->counters().detours, 1u);
  double furthest = 0;
  for (const CurveState& c : rig.controller->reference()->sample(0.05))
    furthest = std::max(furthest, std::fabs(c.y));
  EXPECT_GT(furthest, 0.7);  // the new reference goes round
  EXPECT_THROW(rig.controller->set_obstacles({{{5.0, 0.0}, -1.0}}), harc::InvalidArgument);
}

std::shared_ptr<const OccupancyMap> open_floor(bool dangerous_everywhere) {
  MapGeometry g{400, 200, 0.05, {-5.0, -5.0, 0.0}};
  std::vector<CellState> cells(400 * 200, CellState::kFree);
  std::vector<std::uint8_t> danger(400 * 200, dangerous_everywhere ? 1 : 0);
  return std::make_shared<OccupancyMap>(g, cells, danger);
}

/// The user walks straight on at 0.8 m/s while the reference turns away left.
ControllerOutput oppose_for(Rig& rig, double seconds) {
  rig.controller->set_mode(ControlMode::kBehaviourMap);
  rig.controller->set_reference(ClothoidSpline({Clothoid({0, 0, 0}, 0.5, 0.0, 12.0)}));
  ControllerOutput out;
  for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
    out = rig.step(0.8);
    if (!out.engaged) {
      EXPECT_EQ(out.torque.right, 0.0);
      EXPECT_EQ(out.torque.left, 0.0);
    }
  }
  return out;
}

TEST(Controller, SustainedOppositionDisengagesOutsideDangerousCells) {
  Rig rig({}, nullptr, open_floor(false));
  oppose_for(rig, 6.0);
  EXPECT_GE(rig.controller->counters().disengagements, 1u);
  EXPECT_EQ(rig.controller->counters().suppressed_in_danger, 0u);
}

TEST(Controller, NeverDisengagesInsideDangerousCells) {
  Rig rig({}, nullptr, open_floor(true));
  const ControllerOutput out = oppose_for(rig, 6.0);
  EXPECT_TRUE(out.in_danger);
  EXPECT_TRUE(out.engaged);
  EXPECT_EQ(rig.controller->counters().disengagements, 0u);
  EXPECT_GE(rig.controller->counters().suppressed_in_danger, 1u);
}

TEST(Controller, StairsPriorCountsAsDangerous) {
  Rig rig({}, nullptr, open_floor(false));
  SemanticPriors priors;
  priors.origin = {-5, -5};
  priors.width = 20;
  priors.height = 10;
  priors.stairs.assign(200, 1);
  rig.controller->set_priors(priors);
  oppose_for(rig, 6.0);
  EXPECT_EQ(rig.controller->counters().disengagements, 0u);
  priors.stairs = {1};
  EXPECT_THROW(rig.controller->set_priors(priors), harc::InvalidArgument);
}

TEST(Controller, StopPriorLowersTheTargetYawRate) {
  Rig plain, slowed;
  SemanticPriors priors;
  priors.origin = {-5, -5};
  priors.width = 20;
  priors.height = 10;
  priors.stop_probability.assign(200, 0.5f);
  slowed.controller->set_priors(priors);
  for (Rig* r : {&plain, &slowed}) {
    r->controller->set_mode(ControlMode::kBehaviourMap);
    r->controller->set_reference(ClothoidSpline({Clothoid({0, 0, 0}, 0.5, 0.0, 12.0)}));
  }
  const ControllerOutput a = plain.step(0.8), b = slowed.step(0.8);
  EXPECT_NEAR(b.omega_target, a.omega_target * (1 - 0.8 * 0.5), 1e-9);
}

TEST(Controller, GarbageInNeverThrowsAndNeverCommandsOutOfRange) {
  // Seeded random wheel states, stamps, fixes and obstacles, NaN/inf and huge values mixed
  // in, in every mode: step never throws and every command is finite and within the clamp.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(), -1e300, 1e-300};
  auto value = [&](double scale) { return rng() % 20 == 0 ? specials[rng() % 4] : scale * u(rng); };
  Rig rig({}, nullptr, open_floor(false));
  rig.controller->set_reference(ClothoidSpline({Clothoid({0, 0, 0}, 0.3, 0.0, 12.0)}));
  std::int64_t ticks[2] = {0, 0};
  int commands = 0;
  for (int k = 0; k < 20000; ++k) {
    if (k % 500 == 0) rig.controller->set_mode(static_cast<ControlMode>(rng() % 3));
    if (k % 700 == 0) rig.controller->set_obstacles({{{4.0 + 3 * u(rng), u(rng)}, 0.3}});
    if (k % 300 == 0)
      rig.controller->apply_pose_fix(
          {{value(5), value(5), value(4)}, {value(1), 0, 0, 0, 0.01, 0, 0, 0, 0.01}});
    for (auto& t : ticks)
      t += rng() % 50 == 0 ? static_cast<std::int64_t>(rng() % 1000000)
                           : static_cast<std::int64_t>(rng() % 40);
    const double t = 0.01 * k;
    const ControllerInput in{Time::from_seconds(t + (rng() % 30 == 0 ? value(1) : 0.0)),
                             {{ticks[0], ticks[1]}, {value(1.5), value(1.5)}},
                             {value(3), value(3)}};
    ControllerOutput out;
    ASSERT_NO_THROW(out = rig.controller->step(in, Time::from_seconds(t + 0.005))) << k;
    if (!out.command) continue;
    ++commands;
    ASSERT_TRUE(std::isfinite(out.torque.right) && std::isfinite(out.torque.left)) << k;
    ASSERT_LE(std::fabs(out.torque.right), 0.7) << k;
    ASSERT_LE(std::fabs(out.torque.left), 0.7) << k;
  }
  EXPECT_GT(commands, 15000);
  EXPECT_GT(rig.controller->counters().faults, 100u);
  EXPECT_GT(rig.controller->counters().refused_readings, 100u);
}

TEST(Controller, AReferenceLongerThanTheBoundIsRefused) {
  Rig rig;
  EXPECT_THROW(rig.controller->set_reference(straight(kMaxReferenceLength + 1)),
               harc::InvalidArgument);
  EXPECT_FALSE(rig.controller->reference());
  rig.controller->set_reference(straight(kMaxReferenceLength));
  EXPECT_TRUE(rig.controller->reference());
}

TEST(Controller, PoseFixMovesTheOdometry) {
  Rig rig;
  const PoseFix fix{{0.02, 0.0, 0.0}, {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4}};
  EXPECT_EQ(rig.controller->apply_pose_fix(fix), FixStatus::kApplied);
  EXPECT_NEAR(rig.controller->odometry().pose().x, 0.01, 1e-12);
  // 10 cm off with 1 cm on both sides: outside the gate, refused and counted.
  EXPECT_EQ(rig.controller->apply_pose_fix({{0.11, 0, 0}, fix.covariance}),
            FixStatus::kRefusedGate);
  EXPECT_EQ(rig.controller->counters().refused_fixes, 1u);
}

TEST(Controller, DefaultGainsAreStableOnTheSimulatorsCasters) {
  // Unscaled (gain_scale 1) the derivative terms flip the torque's sign nearly every step
  // on this caster; the default scale must not (docs/walker_arbitration.md has the sweep).
  // Eq. 4.6 as written (τ_β in full: the stiffer case) and the default gated law.
  ControllerConfig eq46;
  eq46.law.direction_gate = DirectionGate::kNone;
  const LoopStats map = close_the_loop(eq46, ControlMode::kBehaviourMap);
  EXPECT_TRUE(map.reached);
  EXPECT_LT(map.sign_flips_per_step, 0.05);
  EXPECT_LE(map.max_abs_torque, 0.7);
  EXPECT_LT(map.rms_lateral, 0.3);  // the map law steers the direction, not onto the line
  const LoopStats gated = close_the_loop({}, ControlMode::kBehaviourMap);
  EXPECT_TRUE(gated.reached);  // at λ = 0.4 (the fake's ε = 0.6) the gate keeps 40 % of τ_β
  EXPECT_LT(gated.sign_flips_per_step, 0.05);
  EXPECT_LE(gated.max_abs_torque, 0.7);
  const LoopStats base = close_the_loop({}, ControlMode::kBaseline);
  EXPECT_TRUE(base.reached);
  EXPECT_LT(base.sign_flips_per_step, 0.05);
  EXPECT_LT(base.rms_lateral, 0.1);  // the baseline holds the walker on its path
}

}  // namespace
