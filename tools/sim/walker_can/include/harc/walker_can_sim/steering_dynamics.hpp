#pragma once
// One front steering caster: J α̈ = τ_motor + τ_hand − b α̇ − τ_c sign(α̇), with stiction
// (the caster stays put while |τ_motor + τ_hand| ≤ τ_s) and hard stops at ±alpha_max.
#include <cstdint>

namespace harc::walker_can_sim {

struct SteeringParams {
  double inertia = 0.02;   ///< J, kg·m² about the steering axis
  double viscous = 0.05;   ///< b, N·m·s/rad
  double coulomb = 0.03;   ///< τ_c, N·m
  double stiction = 0.05;  ///< τ_s, N·m (≥ τ_c)
  double alpha_max = 1.5;  ///< rad
};

class SteeringDynamics {
 public:
  explicit SteeringDynamics(SteeringParams p = {});
  /// Advances by dt (s) with constant torques (N·m); sub-steps of at most 0.5 ms.
  void step(double dt, double tau_motor, double tau_hand);
  double angle() const { return alpha_; }
  double rate() const { return rate_; }
  void reset(double angle = 0.0) {
    alpha_ = angle;
    rate_ = 0.0;
  }

 private:
  SteeringParams p_;
  double alpha_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace harc::walker_can_sim
