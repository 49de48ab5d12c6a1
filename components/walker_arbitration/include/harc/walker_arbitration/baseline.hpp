#pragma once
// The baseline the thesis compares against (§4.6): classic visco-elastic path following of
// one reference path, the walker decides the path.
//
//   θ*_b = θ* − atan(d / lookahead)          (d the signed lateral deviation, left > 0:
//                                             head back onto the path, as a pure pursuit does)
//   σ = 1 + stiffening · min(|d|, max_deviation)
//   τ = −a0 σ (θ − θ*_b) − b0 σ (θ̇ − θ̇*),   θ̇* = ω* = v κ*,   the same τ on both casters,
// clamped to ±max_torque_nm. a and b stiffen linearly with the geometric deviation (the
// further off the path, the harder it pulls), up to max_deviation. θ − θ*_b is wrapped.
// The default a0, b0 are the thesis's direction gains (the τ_β of the behavioural-map law),
// so both controllers pull equally hard on a walker that is on the path but heading off it;
// gain_scale turns them into N·m as SteeringLawConfig::gain_scale does (same value, same why).

#include "harc/walker_arbitration/steering_law.hpp"

namespace harc::walker_arbitration {

struct BaselineConfig {
  double a0 = 25.0;            ///< N·m/rad
  double b0 = 25.0;            ///< N·m·s/rad
  double stiffening = 1.0;     ///< 1/m: a and b double at 1 m off the path
  double max_deviation = 2.0;  ///< m
  double lookahead = 1.5;      ///< m
  double gain_scale = 0.03;    ///< N·m per thesis unit of torque
  double max_torque_nm = 0.7;
};

struct BaselineInput {
  double theta = 0.0, omega = 0.0;                ///< odometry θ, θ̇
  double theta_target = 0.0, omega_target = 0.0;  ///< θ*, ω* at the projection
  double lateral = 0.0;                           ///< d, m
};

struct BaselineTorque {
  WheelPair tau;
  double a = 0.0, b = 0.0;      ///< a0 σ, b0 σ (thesis units, before gain_scale)
  double heading_target = 0.0;  ///< θ*_b
  bool clamped = false;
  bool fault = false;  ///< a non-finite input: tau is zero
};

BaselineTorque baseline_torque(const BaselineInput& input, const BaselineConfig& config);

}  // namespace harc::walker_arbitration
