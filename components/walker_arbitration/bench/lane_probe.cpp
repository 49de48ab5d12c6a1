// A rough proxy for the compliance target, until the simulated user (walker-sim
// branch) and the scenario runner exist: a user who walks their own lane — the reference
// slalom shifted 0.4 m left — and steers the casters by hand (a PD towards their own
// pure-pursuit Ackermann angle, 1.2 m look-ahead) at 0.8 m/s, through the simulator's caster
// model; each controller in turn on the same run. Mean |τ|, the share of steps with |τ| >
// 0.05 N·m, and the walker's mean distance from the user's own lane.
//   walker_lane_probe [--no-direction] [--no-wheel]   (zero the e_β or the e_α gains)
// The classifier is the tests' fake (0.8 for the class the walked segment shows).
#include <harc/walker_can_sim/steering_dynamics.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "../test/control_test_support.hpp"
#include "harc/walker_arbitration/arbitration_controller.hpp"

using namespace harc::walker_arbitration;

int main(int argc, char** argv) {
  ControllerConfig config;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-direction")) config.law.direction = {0, 0, 0, 0};
    if (!std::strcmp(argv[i], "--no-wheel")) config.law.wheel = {0, 0, 0, 0};
  }
  std::vector<Point2> path, lane;
  for (int i = 0; i <= 10; ++i) {
    const double y = i % 4 == 1 ? 1.0 : (i % 4 == 3 ? -1.0 : 0.0);
    path.push_back({2.0 * i, y});
    lane.push_back({2.0 * i, y + 0.4});
  }
  const ClothoidSpline reference = fit_g2_spline(path, {0.0, std::nullopt}).spline;
  const ClothoidSpline own = fit_g2_spline(lane, {0.0, std::nullopt}).spline;
  std::printf(
      "| controller | mean abs torque N·m | share of steps with abs torque > 0.05 N·m | "
      "mean distance from own lane m |\n|---|---|---|---|\n");
  const char* names[] = {"passive", "behaviour map", "baseline"};
  for (int mode = 0; mode < 3; ++mode) {
    testing::FakeClassifier classifier;
    ArbitrationController c(config, classifier, nullptr, nullptr, {0, 0.4, 0});
    c.set_mode(static_cast<ControlMode>(mode));
    c.set_reference(reference);
    testing::KinematicWalker w;
    w.pose = {0, 0.4, 0};
    harc::walker_can_sim::SteeringDynamics caster[2];
    WheelPair tau;
    double t = 0, sum_tau = 0, sum_dev = 0, s_hint = -1;
    int n = 0, intervening = 0;
    for (int k = 0; k < 3000; ++k) {
      const Projection p = project(own, {w.pose.x, w.pose.y}, s_hint);
      s_hint = p.state.s;
      const CurveState goal = own.at(std::min(own.length(), p.state.s + 1.2));
      const double bearing = std::atan2(goal.y - w.pose.y, goal.x - w.pose.x) - w.pose.theta;
      const WheelPair want = ackermann_angles(2.0 * std::sin(bearing) / 1.2, {});
      const double hand[2] = {0.6 * (want.right - caster[0].angle()) - 0.1 * caster[0].rate(),
                              0.6 * (want.left - caster[1].angle()) - 0.1 * caster[1].rate()};
      for (int j = 0; j < 10; ++j) {
        caster[0].step(0.001, tau.right, hand[0]);
        caster[1].step(0.001, tau.left, hand[1]);
        w.alpha = {caster[0].angle(), caster[1].angle()};
        w.advance(0.8, 0.001, 1);
      }
      t += 0.01;
      const ControllerOutput o =
          c.step({harc::Time::from_seconds(t), w.reading(), {caster[0].rate(), caster[1].rate()}},
                 harc::Time::from_seconds(t + 0.001));
      if (o.at_goal) break;
      tau = o.torque;
      if (k > 150) {
        sum_tau += 0.5 * (std::fabs(tau.right) + std::fabs(tau.left));
        sum_dev += std::fabs(p.lateral);
        intervening += std::fabs(tau.right) > 0.05 ? 1 : 0;
        ++n;
      }
    }
    std::printf("| %s | %.4f | %.2f | %.3f |\n", names[mode], sum_tau / n,
                static_cast<double>(intervening) / n, sum_dev / n);
  }
  return 0;
}
