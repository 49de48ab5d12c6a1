#include "harc/manipulator_planner/retreat.hpp"

#include "harc/manipulator_planner/time_parameterization.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>

namespace harc::manipulator_planner {
namespace {

bool at_rest(const TrajectoryKnot& k) {
  return std::all_of(k.qd.begin(), k.qd.end(), [](double v) { return v == 0.0; });
}

/// Static clearance along the straight segment a → b at the planners' check step.
bool segment_clear(const CollisionChecker& checker, const Joints& a, const Joints& b) {
  for (const Joints& q : interpolate_segment(a, b))
    if (checker.distance_to_static(q).distance <= 0.0) return false;
  return true;
}

}  // namespace

void validate(const RetreatConfig& c) {
  HARC_THROW_UNLESS(std::isfinite(c.lookback_s) && c.lookback_s > 0 && c.lookback_s <= 60,
                    c.lookback_s);
  HARC_THROW_UNLESS(std::isfinite(c.sample_s) && c.sample_s > 0 && c.sample_s <= c.lookback_s,
                    c.sample_s);
  HARC_THROW_UNLESS(std::isfinite(c.min_gain_m) && c.min_gain_m >= 0, c.min_gain_m);
  HARC_THROW_UNLESS(c.speed_fraction > 0 && c.speed_fraction <= 1, c.speed_fraction);
}

JointLimits retreat_limits(const JointLimits& limits, const RetreatConfig& c) {
  JointLimits out = limits;
  for (std::size_t j = 0; j < out.max_speed.size(); ++j) {
    out.max_speed[j] *= c.speed_fraction;
    out.max_acceleration[j] *= c.speed_fraction;
  }
  return out;
}

RetreatPath retreat_path(const CollisionChecker& checker, const Trajectory& travelled, double tau,
                         const std::vector<Capsule>& person, const RetreatConfig& c) {
  validate(c);
  RetreatPath out;
  if (person.empty() || travelled.knots.size() < 2) return out;
  tau = std::clamp(tau, 0.0, travelled.duration());
  const Joints here = travelled.at(tau).q;
  out.from_clearance_m = checker.distance_to_human(here, person).distance;
  // Walk back; keep the best sample until the clearance falls by more than 1 mm from it.
  constexpr double kTurnTolerance = 1e-3;
  double best = out.from_clearance_m, best_t = tau;
  const double stop_t = std::max(0.0, tau - c.lookback_s);
  for (double t = tau - c.sample_s; t >= stop_t - 1e-9; t -= c.sample_s) {
    const double clearance =
        checker.distance_to_human(travelled.at(std::max(t, 0.0)).q, person).distance;
    if (clearance > best) {
      best = clearance;
      best_t = std::max(t, 0.0);
    } else if (clearance < best - kTurnTolerance) {
      break;
    }
  }
  if (!(best >= out.from_clearance_m + c.min_gain_m)) return out;
  // The travelled path from τ back to best_t: its rest knots in between are its corners.
  std::vector<Joints> waypoints{here};
  for (auto k = travelled.knots.rbegin(); k != travelled.knots.rend(); ++k)
    if (k->t < tau && k->t > best_t && at_rest(*k) && k->q != waypoints.back())
      waypoints.push_back(k->q);
  const Joints end = travelled.at(best_t).q;
  if (end != waypoints.back()) waypoints.push_back(end);
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    if (!segment_clear(checker, waypoints[i - 1], waypoints[i])) return out;
  out.waypoints = std::move(waypoints);
  out.to_clearance_m = best;
  out.to_tau_s = best_t;
  return out;
}

}  // namespace harc::manipulator_planner
