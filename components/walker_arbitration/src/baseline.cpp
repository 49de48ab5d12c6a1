#include "harc/walker_arbitration/baseline.hpp"

#include <algorithm>
#include <cmath>

namespace harc::walker_arbitration {

BaselineTorque baseline_torque(const BaselineInput& in, const BaselineConfig& config) {
  BaselineTorque out;
  if (!std::isfinite(in.theta) || !std::isfinite(in.omega) || !std::isfinite(in.theta_target) ||
      !std::isfinite(in.omega_target) || !std::isfinite(in.lateral)) {
    out.fault = true;
    return out;
  }
  const double sigma =
      1.0 + config.stiffening * std::min(std::fabs(in.lateral), config.max_deviation);
  out.a = config.a0 * sigma;
  out.b = config.b0 * sigma;
  out.heading_target = in.theta_target - std::atan(in.lateral / config.lookahead);
  const double tau = -config.gain_scale * (out.a * wrap_angle(in.theta - out.heading_target) +
                                           out.b * (in.omega - in.omega_target));
  const double clamped = clamp_torque(tau, config.max_torque_nm, out.clamped);
  out.tau = {clamped, clamped};
  return out;
}

}  // namespace harc::walker_arbitration
