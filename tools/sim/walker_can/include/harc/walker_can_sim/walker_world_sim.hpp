#pragma once
// The walker simulator with a world and a user: WalkerSim (CAN nodes, casters, encoders)
// rolling on a WalkerWorld body, pushed and steered by a SimulatedUser. One step per call,
// time passed in; the user acts at least every max_user_period (1 ms) of simulated time,
// however coarse the caller's steps, so that a simulated clock may jump.
#include <memory>

#include "harc/walker_can_sim/simulated_user.hpp"
#include "harc/walker_can_sim/walker_sim.hpp"
#include "harc/walker_can_sim/walker_world.hpp"

namespace harc::walker_can_sim {

class WalkerWorldSim {
 public:
  /// `sim` and `map` must outlive this object; `sim` gets the world as its body.
  /// @throws InvalidArgument when the start pose puts the footprint into contact.
  WalkerWorldSim(WalkerSim& sim, const OccupancyMap& map, const Pose2& start,
                 UserBehaviour behaviour, UserParams user, std::uint64_t seed,
                 WorldParams world = {});
  ~WalkerWorldSim();
  WalkerWorldSim(const WalkerWorldSim&) = delete;
  WalkerWorldSim& operator=(const WalkerWorldSim&) = delete;

  /// A new goal for the user, who plans their own route from where the walker stands.
  RouteStatus set_goal(const Pose2& goal);
  /// Advances the user and the simulator to `now`.
  void step(Duration now);

  const WorldState& world() const { return world_.state(); }
  const SimulatedUser& user() const { return user_; }
  const UserAction& last_action() const { return action_; }

  static constexpr Duration kMaxUserPeriod{1'000'000};

 private:
  WalkerSim& sim_;
  WalkerWorld world_;
  SimulatedUser user_;
  UserAction action_;
  std::optional<Duration> last_;
};

}  // namespace harc::walker_can_sim
