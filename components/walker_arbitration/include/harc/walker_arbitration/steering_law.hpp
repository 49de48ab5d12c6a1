#pragma once
// The behavioural-map steering law (thesis §4.5; digest §2): Ackermann targets for the two
// front casters and the torques that pull them there, with the authority λ.
//
// Ackermann (rear-axle reference, wheelbase L, front track W, signed curvature κ, left > 0):
//   α*_left  = atan2(L κ, 1 − κ W/2),   α*_right = atan2(L κ, 1 + κ W/2)
// (the inner wheel turns more; for κ > 0 the left one), clamped to ±max_steering;
// κ = ω*/v from the target yaw rate and the measured speed.
//
// Torques, per wheel i (Eq. 4.5–4.7):
//   e_α = α* − α,  ė_α = α̇* − α̇,                 τ_α = a e_α + b ė_α        (Eq. 4.5)
//   e_β = (θ* + α*) − (θ + α) (wrapped),  ė_β = (ω* + α̇*) − (ω + α̇),
//                                                  τ_β = a_β e_β + b_β ė_β
//   τ = λ τ_α + τ_β                                                           (Eq. 4.6)
//   τ = λ (τ_α + τ_β)        with direction_gate = kLambda (the default; a deviation from
//                            Eq. 4.6: at full confidence, λ = 0, the robot lets the user
//                            steer; docs/walker_arbitration.md, "Compliance")
//   λ = 1 − ε,  a = a0 + a1 λ,  b = b0 + b1 λ  (for τ_α and τ_β alike)        (Eq. 4.7)
// with the gains used on the real walker as defaults, in the thesis's units; gain_scale turns
// them into N·m on this actuator (τ_α and τ_β are reported after it). Why 0.03: on the
// simulator's caster (tools/sim/walker_can: J = 0.02 kg·m²) at 100 Hz the derivative terms
// are stable only for gain_scale · (λ b + b_β) · dt / J < 2, i.e. gain_scale < 0.08 at λ = 1;
// unscaled, the law chatters between the clamps every step (docs/walker_arbitration.md,
// "Online control", has the measured sweep). τ is clamped to ±max_torque_nm, below
// the CAN bridge's clamp (deploy/walker/walker_can.yaml: max_torque_nm 0.8), so the bridge
// never has to clamp. Any non-finite input gives zero torque and `fault`, never a NaN out.

#include <cstdint>

#include "harc/walker_arbitration/odometry.hpp"

namespace harc::walker_arbitration {

/// A value per front wheel: right (index 0 in the bridge), left.
struct WheelPair {
  double right = 0.0;
  double left = 0.0;
};

/// Ackermann angles for curvature κ, clamped to ±geometry.max_steering. Non-finite κ → 0.
WheelPair ackermann_angles(double kappa, const WalkerGeometry& geometry);

/// κ = ω*/v; below |v| < min_speed the curvature cannot be recovered from ω* and
/// `kappa_at_rest` (the reference's own curvature) is used, so the casters are still set for
/// the turn ahead when the user starts walking.
double target_curvature(double omega_star, double v, double min_speed, double kappa_at_rest);

/// a = a0 + a1 λ, b = b0 + b1 λ (Eq. 4.7).
struct PdGains {
  double a0 = 0.0, a1 = 0.0, b0 = 0.0, b1 = 0.0;
  double a(double lambda) const { return a0 + a1 * lambda; }
  double b(double lambda) const { return b0 + b1 * lambda; }
};

/// What multiplies τ_β: 1 (Eq. 4.6 as written: the direction term pulls whatever ε says) or
/// λ (it acts only as far as the motion departs from the behavioural map).
enum class DirectionGate : std::uint8_t { kNone, kLambda };

struct SteeringLawConfig {
  PdGains wheel{25.0, 15.0, 15.0, 10.0};    ///< for e_α (N·m/rad, N·m·s/rad)
  PdGains direction{25.0, 0.0, 25.0, 0.0};  ///< for e_β
  DirectionGate direction_gate = DirectionGate::kLambda;
  double gain_scale = 0.03;  ///< N·m per thesis unit of torque
  double max_torque_nm = 0.7;
};

/// The errors of one wheel.
struct WheelErrors {
  double e_alpha = 0.0, de_alpha = 0.0, e_beta = 0.0, de_beta = 0.0;
};

/// What the controller knows for one step, per wheel where it is a pair.
struct SteeringState {
  WheelPair alpha_target, alpha_target_rate;      ///< α*, α̇*
  WheelPair alpha, alpha_rate;                    ///< measured α, α̇
  double theta_target = 0.0, omega_target = 0.0;  ///< θ*, ω*
  double theta = 0.0, omega = 0.0;                ///< odometry θ, ω
};

WheelErrors wheel_errors(const SteeringState& state, bool right);

struct SteeringTorque {
  WheelPair tau;            ///< the command, clamped
  WheelPair tau_alpha;      ///< Eq. 4.5 per wheel, before λ, N·m (gain_scale applied)
  WheelPair tau_beta;       ///< N·m
  double a = 0.0, b = 0.0;  ///< the e_α gains at this λ, thesis units (/walker/arbitration)
  bool clamped = false;
  bool fault = false;  ///< a non-finite input: tau is zero
};

/// Eq. 4.5–4.7 for both wheels at authority λ ∈ [0, 1] (clamped into it).
SteeringTorque arbitration_torque(const SteeringState& state, double lambda,
                                  const SteeringLawConfig& config);

/// ±limit, and whether it bit.
double clamp_torque(double tau, double limit, bool& clamped);

}  // namespace harc::walker_arbitration
