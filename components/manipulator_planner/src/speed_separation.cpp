#include "harc/manipulator_planner/speed_separation.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>

namespace harc::manipulator_planner {

double arm_point_speed(const ArmModel& arm, const Joints& q, const Joints& qd) {
  // Central difference over a short time step: exact for the linear part of the motion,
  // error O(h²) from the curvature (h = 1 ms: below 1e-6 m/s at the UR5e's speeds).
  constexpr double kH = 1e-3;
  Joints ahead = q, behind = q;
  for (std::size_t j = 0; j < q.size(); ++j) {
    ahead[j] += qd[j] * kH;
    behind[j] -= qd[j] * kH;
  }
  const auto a = arm.world_capsules(ahead);
  const auto b = arm.world_capsules(behind);
  double fastest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    fastest = std::max(fastest, (a[i].a - b[i].a).norm() / (2 * kH));
    fastest = std::max(fastest, (a[i].b - b[i].b).norm() / (2 * kH));
  }
  return fastest;
}

double stopping_time(const JointLimits& limits, const Joints& qd, double braking_rad_s2) {
  double t = 0.0;
  for (std::size_t j = 0; j < qd.size(); ++j)
    t = std::max(t, std::abs(qd[j]) / std::max(limits.max_acceleration[j], braking_rad_s2));
  return t;
}

namespace {

void check_config(const SsmConfig& c) {
  // Written as "x >= 0" so that NaN fails too.
  HARC_THROW_UNLESS(c.human_speed_m_s >= 0 && c.reaction_time_s >= 0 && c.intrusion_m >= 0 &&
                        c.human_uncertainty_m >= 0 && c.robot_uncertainty_m >= 0 &&
                        c.comfort_band_m > 0 && c.braking_deceleration_rad_s2 > 0 &&
                        std::isfinite(c.human_speed_m_s + c.reaction_time_s + c.intrusion_m +
                                      c.human_uncertainty_m + c.robot_uncertainty_m),
                    c.human_speed_m_s, c.reaction_time_s, c.intrusion_m, c.human_uncertainty_m,
                    c.robot_uncertainty_m, c.comfort_band_m);
}

}  // namespace

double protective_separation_at_rest(const SsmConfig& c) {
  check_config(c);
  return c.human_speed_m_s * c.reaction_time_s + c.intrusion_m + c.human_uncertainty_m +
         c.robot_uncertainty_m;
}

double planning_clearance(const SsmConfig& c) {
  HARC_THROW_UNLESS(c.planning_band_m >= 0 && c.planning_band_m <= 1, c.planning_band_m);
  return protective_separation_at_rest(c) + c.planning_band_m;
}

ProtectiveSeparation protective_separation(const ArmModel& arm, const Joints& q, const Joints& qd,
                                           const SsmConfig& c) {
  check_config(c);
  ProtectiveSeparation s;
  s.robot_speed_m_s = arm_point_speed(arm, q, qd);
  s.stopping_time_s = stopping_time(arm.limits(), qd, c.braking_deceleration_rad_s2);
  s.human_term_m = c.human_speed_m_s * (c.reaction_time_s + s.stopping_time_s);
  s.reaction_term_m = s.robot_speed_m_s * c.reaction_time_s;
  s.stopping_term_m = s.robot_speed_m_s * s.stopping_time_s / 2;
  // S_p at rest holds v_h·T_r + C + Z_d + Z_r; the rest is what the motion adds.
  s.total_m = protective_separation_at_rest(c) + c.human_speed_m_s * s.stopping_time_s +
              s.reaction_term_m + s.stopping_term_m;
  return s;
}

double ssm_speed_scale(double separation_m, double protective_m, const SsmConfig& config) {
  if (!(separation_m > protective_m)) return 0.0;  // NaN separation stops too
  return std::clamp((separation_m - protective_m) / config.comfort_band_m, 0.0, 1.0);
}

double ssm_time_scale(const ArmModel& arm, const Joints& q, const Joints& qd_path,
                      double separation_m, const SsmConfig& c) {
  if (!(separation_m >= 0)) return 0.0;  // NaN
  const ProtectiveSeparation full = protective_separation(arm, q, qd_path, c);
  const double a = protective_separation_at_rest(c);
  if (separation_m <= a) return 0.0;
  if (separation_m >= full.total_m + c.comfort_band_m) return 1.0;
  const double b =
      c.human_speed_m_s * full.stopping_time_s + full.robot_speed_m_s * c.reaction_time_s;
  const double k = full.robot_speed_m_s * full.stopping_time_s / 2;
  const double lin = b + c.comfort_band_m, rhs = separation_m - a;
  const double sigma =
      k < 1e-12 ? rhs / lin : (-lin + std::sqrt(lin * lin + 4 * k * rhs)) / (2 * k);
  return std::clamp(sigma, 0.0, 1.0);
}

}  // namespace harc::manipulator_planner
