#pragma once
// Certifies a time-parameterised trajectory against the predicted person (human_timeline.hpp):
// conservative advancement in time. At an instant t in slot k with clearance d ≥ margin, the
// arm's capsules can close at most V·Δt in Δt (V = speed_bound of the largest joint speeds of
// the current Hermite segment, motion_bound.hpp), and crossing into slot k+1 costs that
// slot's drift; the next evaluation comes when that budget d − margin is used up. Every
// instant of [t0, t1] is thus proven at ≥ margin from every counted capsule, however thin the
// capsules and however fast the arm, without a fixed sampling step. A moving arm whose
// clearance is below margin + min_progress_m is treated as a violation (so the steps cannot
// shrink without end), as is a run of more than max_evaluations distance queries.
#include "harc/manipulator_planner/human_timeline.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"

#include <cstddef>
#include <limits>

namespace harc::manipulator_planner {

struct CertifyOptions {
  double min_progress_m = 0.002;
  std::size_t max_evaluations = 20000;
};

struct TrajectoryCheck {
  bool safe = true;
  /// Trajectory time of the first instant that could not be certified (when !safe).
  double first_unsafe_t = std::numeric_limits<double>::infinity();
  /// Smallest clearance evaluated (a sample of the distance along the trajectory; exact where
  /// it is small, see HumanTimeline::clearance). +inf when nothing was measured.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  std::size_t evaluations = 0;
};

/// Checks trajectory times [t0, t1]; timeline time = trajectory time + shift (shift =
/// trajectory.start − timeline.zero() in seconds). The trajectory holds its first and last
/// knots outside its span. Past the timeline's end, nothing is safe.
TrajectoryCheck certify(const Trajectory& trajectory, double t0, double t1,
                        const HumanTimeline& timeline, const Joints& lever, double shift = 0.0,
                        const CertifyOptions& options = {});

/// The largest |q̇_j| of every joint over the Hermite segment between knots a and b.
Joints peak_joint_speed(const TrajectoryKnot& a, const TrajectoryKnot& b);

}  // namespace harc::manipulator_planner
