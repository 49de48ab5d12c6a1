// Why SteeringLawConfig::gain_scale is 0.03: the closed loop through the simulator's caster
// model (test/closed_loop_support.hpp) for a range of scales of the thesis gains, both laws.
// A torque whose sign flips nearly every step is the derivative terms going unstable at
// 100 Hz on J = 0.02 kg·m² (bound: gain_scale · (λ b + b_β) · dt / J < 2).
//   walker_gain_sweep
#include <cstdio>

#include "../test/closed_loop_support.hpp"

using namespace harc::walker_arbitration;

int main() {
  std::printf(
      "| law | gain_scale | reached | rms lateral m | mean abs torque N·m | sign flips per step "
      "|\n|---|---|---|---|---|---|\n");
  for (ControlMode mode : {ControlMode::kBehaviourMap, ControlMode::kBaseline}) {
    for (double scale : {1.0, 0.3, 0.1, 0.05, 0.03, 0.02, 0.01}) {
      ControllerConfig config;
      config.law.gain_scale = scale;
      config.baseline.gain_scale = scale;
      const testing::LoopStats s = testing::close_the_loop(config, mode);
      std::printf("| %s | %.2f | %s | %.3f | %.3f | %.2f |\n",
                  mode == ControlMode::kBehaviourMap ? "behaviour map" : "baseline", scale,
                  s.reached ? "yes" : "no", s.rms_lateral, s.mean_abs_torque,
                  s.sign_flips_per_step);
    }
  }
  return 0;
}
