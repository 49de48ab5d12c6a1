#include "harc/walker_can_sim/walker_world.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>

namespace harc::walker_can_sim {

namespace {
Point2 circle_centre(const Pose2& pose, const FootprintCircle& c) {
  return {pose.x + c.x * std::cos(pose.theta), pose.y + c.x * std::sin(pose.theta)};
}
}  // namespace

Pose2 integrate_arc(const Pose2& pose, double v, double omega, double h) {
  const double theta = pose.theta + omega * h;
  if (std::fabs(omega * h) < 1e-9) {
    const double mid = pose.theta + 0.5 * omega * h;  // second order in the tiny turn
    return {pose.x + v * h * std::cos(mid), pose.y + v * h * std::sin(mid),
            walker_arbitration::wrap_angle(theta)};
  }
  const double r = v / omega;
  return {pose.x + r * (std::sin(theta) - std::sin(pose.theta)),
          pose.y - r * (std::cos(theta) - std::cos(pose.theta)),
          walker_arbitration::wrap_angle(theta)};
}

double footprint_clearance(const OccupancyMap& map, const WorldParams& params, const Pose2& pose) {
  double least = std::numeric_limits<double>::infinity();
  for (const FootprintCircle& c : params.footprint) {
    const double clearance =
        map.clearance_at(circle_centre(pose, c)) - 0.5 * map.resolution() - c.radius;
    least = std::min(least, clearance);
  }
  return least;
}

bool footprint_in_danger(const OccupancyMap& map, const WorldParams& params, const Pose2& pose) {
  if (!map.has_dangerous_layer()) return false;
  return std::any_of(
      params.footprint.begin(), params.footprint.end(),
      [&](const FootprintCircle& c) { return map.dangerous_at(circle_centre(pose, c)); });
}

WorldState initial_world_state(const OccupancyMap& map, const WorldParams& params,
                               const Pose2& pose) {
  WorldState s;
  s.pose = pose;
  s.clearance = footprint_clearance(map, params, pose);
  s.min_clearance = s.clearance;
  s.inside_dangerous = footprint_in_danger(map, params, pose);
  return s;
}

WorldState step_world(const OccupancyMap& map, const WorldParams& params, const WorldState& state,
                      double v, double omega, double dt) {
  HARC_THROW_UNLESS(std::isfinite(v) && std::isfinite(omega) && dt >= 0.0, v, omega, dt);
  WorldState next = state;
  next.v = 0.0;
  next.omega = 0.0;
  if (dt == 0.0 || v == 0.0) return next;  // standing: a contact episode neither ends nor starts
  const int moves = std::max(1, static_cast<int>(std::ceil(std::fabs(v) * dt / params.max_move_m)));
  const double h = dt / moves;
  int made = 0;
  for (; made < moves; ++made) {
    const Pose2 candidate = integrate_arc(next.pose, v, omega, h);
    const double clearance = footprint_clearance(map, params, candidate);
    if (clearance <= 0.0) break;  // the wall: this move is not made
    next.pose = candidate;
    next.clearance = clearance;
  }
  const double travelled = made * h;
  next.v = v * travelled / dt;
  next.omega = omega * travelled / dt;
  next.path_length += std::fabs(v) * travelled;
  const bool blocked = made < moves;
  if (blocked && !state.in_contact) ++next.collisions;
  next.in_contact = blocked;
  next.min_clearance = std::min(next.min_clearance, next.clearance);
  next.inside_dangerous = footprint_in_danger(map, params, next.pose);
  return next;
}

WalkerWorld::WalkerWorld(const OccupancyMap& map, WorldParams params, const Pose2& start)
    : map_(map), params_(std::move(params)), state_(initial_world_state(map_, params_, start)) {}

double WalkerWorld::move(double v, double yaw_rate, double dt) {
  state_ = step_world(map_, params_, state_, v, yaw_rate, dt);
  return state_.v;
}

}  // namespace harc::walker_can_sim
