#pragma once
// The controller closing the loop through the walker simulator's caster model (tools/sim/
// walker_can SteeringDynamics: J α̈ = τ − b α̇ − friction, 1 ms steps) and a kinematic walker:
// a user who walks at 0.8 m/s along a 20 m slalom reference without steering. Shared by the
// controller test and the gain sweep (bench/gain_sweep.cpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "control_test_support.hpp"
#include "harc/walker_arbitration/arbitration_controller.hpp"
#include "harc/walker_can_sim/steering_dynamics.hpp"

namespace harc::walker_arbitration::testing {

struct LoopStats {
  double rms_lateral = 0, mean_abs_torque = 0, sign_flips_per_step = 0, max_abs_torque = 0;
  bool reached = false;
};

inline LoopStats close_the_loop(const ControllerConfig& config, ControlMode mode) {
  FakeClassifier classifier;
  classifier.fixed = std::array<double, 3>{0.2, 0.2, 0.6};
  std::vector<Point2> points;
  for (int i = 0; i <= 10; ++i)
    points.push_back({2.0 * i, i % 4 == 1 ? 1.0 : (i % 4 == 3 ? -1.0 : 0.0)});
  ArbitrationController c(config, classifier);
  c.set_mode(mode);
  c.set_reference(fit_g2_spline(points, {0.0, std::nullopt}).spline);
  KinematicWalker w;
  walker_can_sim::SteeringDynamics caster[2];
  WheelPair tau;
  LoopStats st;
  double previous = 0, t = 0;
  int n = 0, flips = 0;
  for (int k = 0; k < 3000; ++k) {
    for (int j = 0; j < 10; ++j) {
      caster[0].step(0.001, tau.right, 0.0);
      caster[1].step(0.001, tau.left, 0.0);
      w.alpha = {caster[0].angle(), caster[1].angle()};
      w.advance(0.8, 0.001, 1);
    }
    t += 0.01;
    const ControllerOutput o =
        c.step({Time::from_seconds(t), w.reading(), {caster[0].rate(), caster[1].rate()}},
               Time::from_seconds(t + 0.001));
    if (o.at_goal) {
      st.reached = true;
      break;
    }
    tau = o.torque;
    if (k > 100) {  // after the first second
      flips += tau.right * previous < 0 ? 1 : 0;
      st.rms_lateral += o.lateral * o.lateral;
      st.mean_abs_torque += std::fabs(tau.right);
      st.max_abs_torque =
          std::max(st.max_abs_torque, std::max(std::fabs(tau.right), std::fabs(tau.left)));
      ++n;
    }
    previous = tau.right;
  }
  st.rms_lateral = std::sqrt(st.rms_lateral / n);
  st.mean_abs_torque /= n;
  st.sign_flips_per_step = static_cast<double>(flips) / n;
  return st;
}

}  // namespace harc::walker_arbitration::testing
