#include "harc/walker_arbitration/clearance_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace harc::walker_arbitration {

namespace {

double footprint_clearance(const OccupancyMap& map, const Pose2& p,
                           const ClearanceGuardConfig& config) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  double least = std::numeric_limits<double>::infinity();
  for (const FootprintDisc& d : config.footprint) {
    const Point2 centre{p.x + d.x * c, p.y + d.x * s};
    least = std::min(least, map.clearance_at(centre) - 0.5 * map.resolution() - d.radius);
  }
  return least;
}

/// The pose after `s` m along the arc of curvature κ (exact, as the simulator integrates).
Pose2 along_arc(const Pose2& p, double kappa, double s) {
  if (std::fabs(kappa * s) < 1e-9)
    return {p.x + s * std::cos(p.theta), p.y + s * std::sin(p.theta), p.theta};
  const double theta = p.theta + kappa * s;
  return {p.x + (std::sin(theta) - std::sin(p.theta)) / kappa,
          p.y - (std::cos(theta) - std::cos(p.theta)) / kappa, theta};
}

double sampling_step(const ClearanceGuardConfig& config) { return std::max(0.01, config.step_m); }

}  // namespace

double travel_distance(double v, double a, double t) {
  if (!(v > 0.0) || !(t > 0.0)) return 0.0;
  if (a < 0.0 && v + a * t <= 0.0) return v * v / (2.0 * -a);  // stopped before t
  return v * t + 0.5 * a * t * t;
}

double arc_clearance(const OccupancyMap& map, const Pose2& pose, double kappa, double length,
                     const ClearanceGuardConfig& config) {
  double least = footprint_clearance(map, pose, config);
  const double step = sampling_step(config);
  for (double s = step; s < length + 0.5 * step; s += step)
    least = std::min(least, footprint_clearance(map, along_arc(pose, kappa, s), config));
  return least;
}

double clear_distance(const OccupancyMap& map, const Pose2& pose, double kappa, double length,
                      double floor, const ClearanceGuardConfig& config) {
  const double step = sampling_step(config);
  double last_clear = 0.0;
  for (double s = step; s < length + 0.5 * step; s += step) {
    const double at = std::min(s, length);
    if (footprint_clearance(map, along_arc(pose, kappa, at), config) < floor) return last_clear;
    last_clear = at;
  }
  return length;
}

ClearanceTorque clearance_torque(const OccupancyMap& map, const Pose2& pose, double v, double accel,
                                 const std::array<double, 2>& alpha,
                                 const std::array<double, 2>& alpha_rate,
                                 const WalkerGeometry& geometry,
                                 const ClearanceGuardConfig& config) {
  ClearanceTorque out;
  const bool finite = std::isfinite(v) && std::isfinite(accel) && std::isfinite(pose.x) &&
                      std::isfinite(pose.y) && std::isfinite(pose.theta) &&
                      std::isfinite(alpha[0]) && std::isfinite(alpha[1]) &&
                      std::isfinite(alpha_rate[0]) && std::isfinite(alpha_rate[1]);
  if (!config.enabled || !finite || v < config.min_speed || geometry.wheelbase <= 0.0 ||
      config.candidates < 2)
    return out;
  const double length = std::max(config.min_horizon_m, travel_distance(v, accel, config.horizon_s));
  // "Closing in": below the margin and nearer than now (a walker already within the margin is
  // not alarmed by the wall it runs along, and its own pose does not block every turn alike).
  const double floor = std::min(config.margin_m, footprint_clearance(map, pose, config));
  out.present_kappa =
      (std::tan(alpha[0]) + std::tan(alpha[1])) / (2.0 * geometry.wheelbase);  // Eq. C1
  out.present_clearance = arc_clearance(map, pose, out.present_kappa, length, config);
  if (clear_distance(map, pose, out.present_kappa, length, floor, config) >= length)
    return out;  // Eq. C2
  out.active = true;
  // The clear turn nearest κ_u; failing that, the one that keeps clear the longest.
  double best_gap = std::numeric_limits<double>::infinity();
  double longest = -1.0, longest_gap = std::numeric_limits<double>::infinity();
  double nearest_clear = out.present_kappa, farthest_reaching = out.present_kappa;
  for (int j = 0; j < config.candidates; ++j) {
    const double kappa = -config.max_kappa + 2.0 * config.max_kappa * j / (config.candidates - 1);
    const double gap = std::fabs(kappa - out.present_kappa);
    const double reach = clear_distance(map, pose, kappa, length, floor, config);
    if (reach >= length && gap < best_gap) {
      best_gap = gap;
      nearest_clear = kappa;
      out.clear_turn = true;
    }
    if (reach > longest || (reach == longest && gap < longest_gap)) {
      longest = reach;
      longest_gap = gap;
      farthest_reaching = kappa;
    }
  }
  out.guard_kappa = out.clear_turn ? nearest_clear : farthest_reaching;
  const WheelPair target = ackermann_angles(out.guard_kappa, geometry);  // Eq. C3
  const auto pull = [&](double wanted, double a, double rate) {
    return std::clamp(config.stiffness * (wanted - a) - config.damping * rate,
                      -config.max_torque_nm, config.max_torque_nm);
  };
  out.torque = {pull(target.right, alpha[0], alpha_rate[0]),
                pull(target.left, alpha[1], alpha_rate[1])};
  return out;
}

}  // namespace harc::walker_arbitration
