#include "harc/walker_can_sim/steering_dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace harc::walker_can_sim {

SteeringDynamics::SteeringDynamics(SteeringParams p) : p_(p) {}

void SteeringDynamics::step(double dt, double tau_motor, double tau_hand) {
  if (!(dt > 0.0)) return;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.0005)));
  const double h = dt / n;
  const double drive = tau_motor + tau_hand;
  for (int i = 0; i < n; ++i) {
    if (std::fabs(rate_) < 1e-4 && std::fabs(drive) <= p_.stiction) {
      rate_ = 0.0;  // stuck: static friction holds the caster
      continue;
    }
    const double dir =
        std::fabs(rate_) >= 1e-4 ? (rate_ > 0 ? 1.0 : -1.0) : (drive > 0 ? 1.0 : -1.0);
    const double acc = (drive - p_.viscous * rate_ - p_.coulomb * dir) / p_.inertia;
    const double next = rate_ + acc * h;
    // Coulomb friction may stop the caster within the step, never reverse it.
    rate_ = (std::fabs(rate_) >= 1e-4 && next * rate_ < 0 && std::fabs(drive) <= p_.stiction)
                ? 0.0
                : next;
    alpha_ += rate_ * h;
    if (std::fabs(alpha_) > p_.alpha_max) {
      alpha_ = std::copysign(p_.alpha_max, alpha_);
      rate_ = 0.0;  // hard stop, inelastic
    }
  }
}

}  // namespace harc::walker_can_sim
