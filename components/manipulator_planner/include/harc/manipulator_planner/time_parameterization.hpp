#pragma once
// Rest-to-rest time parameterisation of a piecewise-linear joint path: each segment is a
// synchronised trapezoidal velocity profile, q(t) = q_i + (q_{i+1} − q_i)·s(t) with s from
// 0 to 1, the peak ṡ = min_j v_j/|Δ_j| and s̈ = min_j a_j/|Δ_j| (so every joint stays within
// its speed and acceleration limit and all finish together); a triangle when the segment is
// too short to reach the peak. The arm stops at every waypoint. Each phase has constant
// acceleration, so the cubic Hermite between the knots (motion_planner.hpp) reproduces the
// profile exactly.
#include "harc/manipulator_planner/arm_model.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"

#include <vector>

namespace harc::manipulator_planner {

/// @param path ≥ 1 configurations; consecutive equal ones are skipped
/// @return knots from t = 0 (start at rest) to the end (at rest); one knot for a single point
/// @throws InvalidArgument for an empty path or a non-finite configuration
Trajectory rest_to_rest(const std::vector<Joints>& path, const JointLimits& limits,
                        Time start = Time{});

/// Largest joint-space step (max over joints of |Δq_j|, rad) between consecutive samples
/// when checking a straight segment: the arm's capsules move at most ~1 m per rad (the
/// UR5e's reach), so 0.01 rad keeps a contact from slipping between samples by more than
/// ~1 cm, which the clearances cover.
inline constexpr double kSegmentCheckStepRad = 0.01;

/// Configurations from a to b (both included) spaced at most `step` rad on every joint.
std::vector<Joints> interpolate_segment(const Joints& a, const Joints& b,
                                        double step = kSegmentCheckStepRad);

}  // namespace harc::manipulator_planner
