#include "harc/manipulator_planner/motion_bound.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace harc::manipulator_planner {

Joints lever_arms(const ArmModel& arm) {
  // Distance between consecutive frame origins: ^{k-1}T_k translates by d_k along z and a_k
  // along the rotated x.
  std::array<double, 7> chain{};  // chain[f] = Σ_{k=1}^{f} √(d_k² + a_k²)
  for (std::size_t k = 1; k <= 6; ++k)
    chain[k] = chain[k - 1] + std::hypot(Ur5eDh::kD[k - 1], Ur5eDh::kA[k - 1]);
  Joints lever{};
  for (const LinkCapsule& c : arm.capsules()) {
    const double reach = std::max(c.local.a.norm(), c.local.b.norm());
    const auto f = static_cast<std::size_t>(c.frame);
    for (std::size_t m = 0; m < 6 && m < f; ++m)
      lever[m] = std::max(lever[m], chain[f] - chain[m] + reach);
  }
  return lever;
}

double displacement_bound(const Joints& lever, const Joints& a, const Joints& b) {
  double s = 0.0;
  for (std::size_t m = 0; m < 6; ++m) s += lever[m] * std::abs(b[m] - a[m]);
  return s;
}

double speed_bound(const Joints& lever, const Joints& joint_speed) {
  double s = 0.0;
  for (std::size_t m = 0; m < 6; ++m) s += lever[m] * std::abs(joint_speed[m]);
  return s;
}

}  // namespace harc::manipulator_planner
