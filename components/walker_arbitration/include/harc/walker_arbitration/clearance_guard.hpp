#pragma once
// The clearance guard: when the walker's present turn would bring its frame into a wall within
// the look-ahead, steer the casters to the nearest turn that does not close in on a wall,
// whatever λ says (docs/walker_arbitration.md, "Clearance guard"). An addition to the thesis's
// law: the behavioural map answers "is this manoeuvre normal here?", not "is the frame about
// to touch the doorframe?", so a confident user (λ ≈ 0) drifting into a wall would get no help.
// DDS-free: a plain function of the map and the walker's state.
//
// Present curvature, from the measured casters (the bicycle model of Eq. 4.1 / W1):
//   κ_u = (tan α_r + tan α_l) / (2 L)                                               (Eq. C1)
// Footprint clearance c(p): circles on the body axis, each the map's distance field at its
// centre − half a cell − its radius, the least of them, as the simulator counts contact
// (tools/sim/walker_can walker_world.hpp Eq. W3). A pose along a path *closes in* when
// c < min(margin, c(p₀)): below the margin and nearer than the walker is now, so a walker
// already within the margin, running parallel to a wall, is not alarmed by the wall it keeps
// to, and every turn is not equally "blocked" by the pose it starts from.
// Travel over t seconds at speed v and measured acceleration a, never past a stop:
//   s(t) = v t + ½ a t² while v + a t > 0, v² / (2 |a|) after                      (Eq. C4)
// The horizon D = max(d_min, s(t_h)) (a user slowing to a stop before a wall is not turned).
// If the present arc (κ_u held) does not close in within D, the guard does nothing (Eq. C2).
// Otherwise it picks, among `candidates` curvatures evenly over [−κ_max, κ_max], the one
// nearest κ_u whose arc does not close in within D (none: the one that keeps clear the
// longest, ties to the nearest κ_u), κ_g, and pulls each caster towards its Ackermann angle
// α*_g (steering_law.hpp):
//   τ_i = clamp(k (α*_g,i − α_i) − d α̇_i, ±τ_max)                                     (Eq. C3)
// Nothing when not walking forwards (v < v_min: a user backing off a wall is not pushed).
#include <array>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"
#include "harc/walker_arbitration/odometry.hpp"
#include "harc/walker_arbitration/steering_law.hpp"

namespace harc::walker_arbitration {

struct FootprintDisc {
  double x = 0.0;  ///< m ahead of the rear axle, on the body axis
  double radius = 0.0;
};

struct ClearanceGuardConfig {
  bool enabled = true;
  /// The FriWalk's frame (the simulator's footprint, tools/sim/walker_can WorldParams).
  std::vector<FootprintDisc> footprint{{0.05, 0.3}, {0.3, 0.3}, {0.55, 0.3}};
  double horizon_s = 0.5;      ///< t_h
  double min_horizon_m = 0.1;  ///< d_min
  double step_m = 0.05;        ///< path sampling
  double margin_m = 0.02;      ///< the clearance a path must keep
  int candidates = 25;
  double max_kappa = 4.0;      ///< κ_max, 1/m: about a walking user's tightest turn
  double stiffness = 1.5;      ///< k, N·m/rad
  double damping = 0.2;        ///< d, N·m·s/rad
  double max_torque_nm = 0.6;  ///< τ_max, within the law's clamp
  double min_speed = 0.05;     ///< v_min, m/s
};

struct ClearanceTorque {
  bool active = false;                            ///< the present arc closes in within D
  WheelPair torque;                               ///< N·m, right, left
  double present_kappa = 0.0, guard_kappa = 0.0;  ///< κ_u, κ_g, 1/m
  double present_clearance = 0.0;                 ///< least c along the present arc over D, m
  bool clear_turn = false;                        ///< κ_g does not close in within D
};

/// Eq. C4: metres travelled in `t` s from speed `v` (≥ 0) at acceleration `a`.
double travel_distance(double v, double a, double t);

/// The least footprint clearance along the arc of curvature `kappa` from `pose` over
/// `length` m (the pose itself included).
double arc_clearance(const OccupancyMap& map, const Pose2& pose, double kappa, double length,
                     const ClearanceGuardConfig& config);

/// How far along the arc of `kappa` from `pose` the footprint keeps clearance ≥ `floor`: the
/// arc length of the last sample before the first that does not, `length` when none (the
/// pose itself not counted).
double clear_distance(const OccupancyMap& map, const Pose2& pose, double kappa, double length,
                      double floor, const ClearanceGuardConfig& config);

/// Eq. C1–C4 for the walker at `pose` (rear axle) moving at `v` with acceleration `accel`,
/// its casters at `alpha` turning at `alpha_rate` (right, left). Any non-finite input gives
/// no torque.
ClearanceTorque clearance_torque(const OccupancyMap& map, const Pose2& pose, double v, double accel,
                                 const std::array<double, 2>& alpha,
                                 const std::array<double, 2>& alpha_rate,
                                 const WalkerGeometry& geometry,
                                 const ClearanceGuardConfig& config);

}  // namespace harc::walker_arbitration
