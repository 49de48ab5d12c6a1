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

}  // namespace

double arc_clearance(const OccupancyMap& map, const Pose2& pose, double kappa, double length,
                     const ClearanceGuardConfig& config) {
  double least = footprint_clearance(map, pose, config);
  const double step = std::max(0.01, config.step_m);
  for (double s = step; s < length + 0.5 * step; s += step)
    least = std::min(least, footprint_clearance(map, along_arc(pose, kappa, s), config));
  return least;
}

ClearanceTorque clearance_torque(const OccupancyMap& map, const Pose2& pose, double v,
                                 const std::array<double, 2>& alpha,
                                 const std::array<double, 2>& alpha_rate,
                                 const WalkerGeometry& geometry,
                                 const ClearanceGuardConfig& config) {
  ClearanceTorque out;
  const bool finite = std::isfinite(v) && std::isfinite(pose.x) && std::isfinite(pose.y) &&
                      std::isfinite(pose.theta) && std::isfinite(alpha[0]) &&
                      std::isfinite(alpha[1]) && std::isfinite(alpha_rate[0]) &&
                      std::isfinite(alpha_rate[1]);
  if (!config.enabled || !finite || v < config.min_speed || geometry.wheelbase <= 0.0 ||
      config.candidates < 2)
    return out;
  const double length = std::max(config.min_horizon_m, v * config.horizon_s);
  out.present_kappa =
      (std::tan(alpha[0]) + std::tan(alpha[1])) / (2.0 * geometry.wheelbase);  // Eq. C1
  out.present_clearance = arc_clearance(map, pose, out.present_kappa, length, config);
  if (out.present_clearance >= config.margin_m) return out;
  out.active = true;
  // The nearest curvature that keeps the margin; failing that, the one with the most room.
  const double kappa_max = config.max_kappa;
  double best_gap = std::numeric_limits<double>::infinity(), best_room = -1e9;
  double nearest_clear = out.present_kappa, roomiest = out.present_kappa;
  bool any_clear = false;
  for (int j = 0; j < config.candidates; ++j) {
    const double kappa = -kappa_max + 2.0 * kappa_max * j / (config.candidates - 1);
    const double room = arc_clearance(map, pose, kappa, length, config);
    if (room >= config.margin_m && std::fabs(kappa - out.present_kappa) < best_gap) {
      best_gap = std::fabs(kappa - out.present_kappa);
      nearest_clear = kappa;
      any_clear = true;
    }
    if (room > best_room) {
      best_room = room;
      roomiest = kappa;
    }
  }
  out.guard_kappa = any_clear ? nearest_clear : roomiest;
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
