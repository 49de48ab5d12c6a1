#pragma once
// Rest-to-rest motion along the straight joint-space line a → b with every joint within its
// speed and acceleration limits: a trapezoidal profile of the path parameter s ∈ [0, 1],
//     q(t) = a + s(t)·(b − a),   ṡ ≤ V = min_j v_j / |Δq_j|,   |s̈| ≤ A = min_j α_j / |Δq_j|,
// which reaches speed min(V, √A) and is triangular when the edge is too short to cruise
// (Biagiotti & Melchiorri, "Trajectory Planning for Automatic Machines and Robots", §3.2.1).
// All joints start and stop together, so the arm stays on the line the roadmap checked.
//
// As trajectory knots: (0, a, 0), end of acceleration, start of deceleration, (T, b, 0). The
// cubic Hermite between two knots of a quadratic or linear phase is that phase itself (the
// cubic through two points and two slopes is unique), so Trajectory::at reproduces the profile
// exactly and its limits hold between the knots.
#include "harc/manipulator_planner/arm_model.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"

#include <vector>

namespace harc::manipulator_planner {

struct EdgeProfile {
  double duration = 0.0;  ///< s; 0 when a == b
  double accel_time = 0.0;
  double cruise_time = 0.0;
  double peak_rate = 0.0;  ///< ṡ at the top, 1/s
};

/// The fastest synchronised trapezoid from a to b within `limits`.
EdgeProfile edge_profile(const JointLimits& limits, const Joints& a, const Joints& b);

/// Appends the knots of the profile, departing at t0, to `out` (the departure knot only when
/// out is empty or ends before t0; a wait at a is a knot (t0, a, 0) after the last one).
void append_edge(const EdgeProfile& profile, const Joints& a, const Joints& b, double t0,
                 std::vector<TrajectoryKnot>& out);

}  // namespace harc::manipulator_planner
