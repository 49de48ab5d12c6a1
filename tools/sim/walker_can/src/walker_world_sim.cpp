#include "harc/walker_can_sim/walker_world_sim.hpp"

#include <harc/base/check.hpp>

namespace harc::walker_can_sim {

namespace {
WorldParams with_sim_geometry(WorldParams world, const WalkerSimParams& sim) {
  world.wheelbase = sim.wheelbase;
  world.track = sim.track;
  return world;
}
}  // namespace

WalkerWorldSim::WalkerWorldSim(WalkerSim& sim, const OccupancyMap& map, const Pose2& start,
                               UserBehaviour behaviour, UserParams user, std::uint64_t seed,
                               WorldParams world)
    : sim_(sim),
      world_(map, with_sim_geometry(std::move(world), sim.params()), start),
      user_(behaviour, std::move(user), world_.params(), seed) {
  const double clearance = world_.state().clearance;
  HARC_THROW_UNLESS(clearance > 0.0, start.x, start.y, start.theta, clearance);
  sim_.attach_body(&world_);
}

WalkerWorldSim::~WalkerWorldSim() { sim_.attach_body(nullptr); }

RouteStatus WalkerWorldSim::set_goal(const Pose2& goal) {
  return user_.set_goal(world_.map(), world_.state().pose, goal);
}

void WalkerWorldSim::step(Duration now) {
  if (!last_) last_ = now;
  while (*last_ < now) {
    const Duration next = std::min(now, *last_ + kMaxUserPeriod);
    const double dt = std::chrono::duration<double>(next - *last_).count();
    UserObservation obs;
    obs.t = std::chrono::duration<double>(*last_).count();
    obs.pose = world_.state().pose;
    obs.in_contact = world_.state().in_contact;
    obs.clearance = world_.state().clearance;
    for (int i = 0; i < 2; ++i) {
      obs.alpha[i] = sim_.angle(i);
      obs.alpha_rate[i] = sim_.rate(i);
      obs.motor_torque[i] = sim_.motor_torque(i);
    }
    action_ = user_.act(obs, dt);
    sim_.set_walking_speed(action_.speed);
    sim_.set_hand_torque(action_.hand_torque[0], action_.hand_torque[1]);
    sim_.tick(next);
    last_ = next;
  }
  sim_.tick(now);
}

}  // namespace harc::walker_can_sim
