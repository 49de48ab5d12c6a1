#include "harc/walker_arbitration/steering_law.hpp"

#include <algorithm>
#include <cmath>

namespace harc::walker_arbitration {

WheelPair ackermann_angles(double kappa, const WalkerGeometry& g) {
  if (!std::isfinite(kappa)) return {};
  const double lk = g.wheelbase * kappa;
  const double half = 0.5 * kappa * g.front_track;
  // atan2 keeps the right quadrant past |κ| W/2 = 1 (turning centre between the casters);
  // the clamp then holds the caster at its stop.
  const double left = std::atan2(lk, 1.0 - half);
  const double right = std::atan2(lk, 1.0 + half);
  return {std::clamp(right, -g.max_steering, g.max_steering),
          std::clamp(left, -g.max_steering, g.max_steering)};
}

double target_curvature(double omega_star, double v, double min_speed, double kappa_at_rest) {
  if (std::fabs(v) < min_speed) return kappa_at_rest;
  return omega_star / v;
}

WheelErrors wheel_errors(const SteeringState& s, bool right) {
  const double at = right ? s.alpha_target.right : s.alpha_target.left;
  const double dat = right ? s.alpha_target_rate.right : s.alpha_target_rate.left;
  const double a = right ? s.alpha.right : s.alpha.left;
  const double da = right ? s.alpha_rate.right : s.alpha_rate.left;
  WheelErrors e;
  e.e_alpha = at - a;
  e.de_alpha = dat - da;
  e.e_beta = wrap_angle((s.theta_target + at) - (s.theta + a));
  e.de_beta = (s.omega_target + dat) - (s.omega + da);
  return e;
}

double clamp_torque(double tau, double limit, bool& clamped) {
  if (tau > limit) {
    clamped = true;
    return limit;
  }
  if (tau < -limit) {
    clamped = true;
    return -limit;
  }
  return tau;
}

SteeringTorque arbitration_torque(const SteeringState& state, double lambda,
                                  const SteeringLawConfig& config) {
  SteeringTorque out;
  const WheelErrors e[2] = {wheel_errors(state, true), wheel_errors(state, false)};
  bool finite = std::isfinite(lambda);
  for (const WheelErrors& w : e)
    finite = finite && std::isfinite(w.e_alpha) && std::isfinite(w.de_alpha) &&
             std::isfinite(w.e_beta) && std::isfinite(w.de_beta);
  if (!finite) {
    out.fault = true;
    return out;
  }
  const double l = std::clamp(lambda, 0.0, 1.0);
  out.a = config.wheel.a(l);
  out.b = config.wheel.b(l);
  const double a_beta = config.direction.a(l), b_beta = config.direction.b(l);
  double tau_alpha[2], tau_beta[2], tau[2];
  for (int i = 0; i < 2; ++i) {
    tau_alpha[i] = config.gain_scale * (out.a * e[i].e_alpha + out.b * e[i].de_alpha);  // Eq. 4.5
    tau_beta[i] = config.gain_scale * (a_beta * e[i].e_beta + b_beta * e[i].de_beta);
    const double beta_share = config.direction_gate == DirectionGate::kLambda ? l : 1.0;
    tau[i] = clamp_torque(l * tau_alpha[i] + beta_share * tau_beta[i], config.max_torque_nm,
                          out.clamped);  // Eq. 4.6 (kNone), λ (τ_α + τ_β) (kLambda)
  }
  out.tau_alpha = {tau_alpha[0], tau_alpha[1]};
  out.tau_beta = {tau_beta[0], tau_beta[1]};
  out.tau = {tau[0], tau[1]};
  return out;
}

}  // namespace harc::walker_arbitration
