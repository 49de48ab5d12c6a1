#pragma once
// The simulated walker in the map frame (docs/walker_sim.md, "World"): its pose from the
// simulator's own bicycle model, its footprint against the occupied cells of a map, contacts
// counted and the clearance tracked. DDS-free; time is the step's dt.
//
// Pose: the rear-axle centre (x, y) and heading θ. With the travelled speed v and the yaw
// rate ω = v (tan α_r + tan α_l) / (2 L) held over a step (Eq. W1), the motion is the exact
// arc (Eq. W2): θ⁺ = θ + ω h, x⁺ = x + v/ω (sin θ⁺ − sin θ), y⁺ = y − v/ω (cos θ⁺ − cos θ)
// (the straight line when ω ≈ 0). These are the motions the rear encoders report.
//
// Footprint: circles on the body's axis (x forward from the rear axle). A circle's clearance
// is the map's clearance at its centre (centre of its cell to the centre of the nearest cell
// that is not free) less half a cell (the obstacle cell's half width) less its radius; the
// footprint's clearance is the least of its circles' (Eq. W3), within about one cell of the
// true distance. Clearance ≤ 0 is contact.
//
// Contact: a step is cut into moves of at most max_move_m; the first move that would bring
// the footprint into contact is not made and the walker stops there (the wall takes the
// push). One collision is counted per contact episode: it starts with a blocked step and
// ends with the next step that moves the walker its full length.
#include <cstdint>
#include <limits>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"
#include "harc/walker_can_sim/walker_body.hpp"

namespace harc::walker_can_sim {

using walker_arbitration::OccupancyMap;
using walker_arbitration::Point2;
using walker_arbitration::Pose2;

struct FootprintCircle {
  double x = 0.0;  ///< m ahead of the rear axle, on the body's axis
  double radius = 0.0;
};

struct WorldParams {
  double wheelbase = 0.6;  ///< L, m: rear axle to the front casters (WalkerSimParams's)
  double track = 0.55;     ///< W, m: between the casters, for the user's Ackermann targets
  /// The FriWalk's frame, about 0.75 m × 0.6 m from 0.1 m behind the rear axle.
  std::vector<FootprintCircle> footprint{{0.05, 0.3}, {0.3, 0.3}, {0.55, 0.3}};
  double max_move_m = 0.01;  ///< contact is checked at least every this many metres
};

struct WorldState {
  Pose2 pose;                ///< rear-axle centre, map frame
  double v = 0.0;            ///< travelled speed in the last step, m/s
  double omega = 0.0;        ///< travelled yaw rate in the last step, rad/s
  double path_length = 0.0;  ///< m travelled in all
  std::uint32_t collisions = 0;
  bool in_contact = false;
  double clearance = std::numeric_limits<double>::infinity();      ///< now, m (Eq. W3)
  double min_clearance = std::numeric_limits<double>::infinity();  ///< since the start, m
  bool inside_dangerous = false;  ///< a footprint circle's centre lies in a dangerous cell
};

/// Exact arc of Eq. W2 over h seconds.
Pose2 integrate_arc(const Pose2& pose, double v, double omega, double h);

/// Footprint clearance at `pose` (Eq. W3), m; ≤ 0 is contact.
double footprint_clearance(const OccupancyMap& map, const WorldParams& params, const Pose2& pose);
bool footprint_in_danger(const OccupancyMap& map, const WorldParams& params, const Pose2& pose);

/// A world state at `pose`, its clearance and danger evaluated (no collision counted even
/// when it is in contact: a start inside a wall is the caller's mistake to check).
WorldState initial_world_state(const OccupancyMap& map, const WorldParams& params,
                               const Pose2& pose);

/// One step: state + inputs (speed v, yaw rate ω, held for dt s) → new state.
/// @throws InvalidArgument for a non-finite v or ω, or dt < 0.
WorldState step_world(const OccupancyMap& map, const WorldParams& params, const WorldState& state,
                      double v, double omega, double dt);

/// The world as the WalkerSim's body: it keeps the state and answers move() with step_world.
/// The map must outlive it.
class WalkerWorld final : public WalkerBody {
 public:
  WalkerWorld(const OccupancyMap& map, WorldParams params, const Pose2& start);
  double move(double v, double yaw_rate, double dt) override;
  const WorldState& state() const { return state_; }
  const WorldParams& params() const { return params_; }
  const OccupancyMap& map() const { return map_; }

 private:
  const OccupancyMap& map_;
  WorldParams params_;
  WorldState state_;
};

}  // namespace harc::walker_can_sim
