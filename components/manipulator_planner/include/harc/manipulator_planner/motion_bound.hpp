#pragma once
// How far the arm's capsules can move for a joint motion: the bound every swept check in the
// planner steps by (roadmap edges against the cell, trajectories against the person).
//
// A point p of a capsule segment carried by frame f moves, for joint velocities q̇, at
//     |ṗ| = |Σ_{m<f} q̇_m ẑ_m × (p − o_m)| ≤ Σ_m |q̇_m| · R_m,
// where o_m lies on joint m's axis and R_m bounds |p − o_m| over every segment point that
// joint m moves. By the triangle inequality along the DH chain,
//     R_m = max over capsules of frame f > m of  Σ_{k=m+1}^{f} √(d_k² + a_k²) + |end point|,
// a constant of the arm (lever_arms()). A capsule's distance to anything changes at most as
// fast as its segment's points, so a configuration with clearance d stays at clearance ≥ d − δ
// while the weighted joint displacement Σ R_m |Δq_m| ≤ δ: stepping by the clearance itself
// cannot skip a contact, whatever the capsule sizes (conservative advancement).
#include "harc/manipulator_planner/arm_model.hpp"

namespace harc::manipulator_planner {

/// R_m of the contract above for the arm's capsules (tool included), metres per radian.
Joints lever_arms(const ArmModel& arm);

/// Σ_m R_m |Δq_m|: a bound on how far any capsule point moves along the straight joint-space
/// path from a to b (and on the speed, m/s, when the arguments are joint speeds).
double displacement_bound(const Joints& lever, const Joints& a, const Joints& b);
double speed_bound(const Joints& lever, const Joints& joint_speed);

}  // namespace harc::manipulator_planner
