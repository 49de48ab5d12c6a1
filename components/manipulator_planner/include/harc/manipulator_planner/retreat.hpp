#pragma once
// Retreat: when the person comes within S_p at rest (protective_separation_at_rest) of an arm
// the reactive layer has stopped, waiting leaves the contact to the person alone (every
// contact the scenario counted began with the arm at rest). The arm backs away instead, along
// the path it came by: that path was collision-free against the table and obstacles when it
// was planned (and is checked again here at kSegmentCheckStepRad), so backing along it needs
// no planner and no roadmap.
//
// retreat_path() walks the travelled plan back from τ in steps of sample_s (plan time, at
// most lookback_s), measuring the clearance to the person's present capsules, and ends at the
// sample with the most clearance before it falls again (by more than 1 mm: the path turns
// towards the person). Between rest knots every harc plan is a straight joint-space segment
// (roadmap edges, stop_and_go, RRT's rest-to-rest waypoints), so the returned waypoints are
// q(τ), the rest knots passed on the way back, and the end: exactly the travelled path.
//
// Speed: the retreat moves away from the person, so the robot terms of S_p (S_r, S_s: the arm
// closing in during reaction and braking) do not apply to it; what must not happen is the arm
// approaching. It runs rest-to-rest at speed_fraction of the joint limits, and the loop stops
// it (planner_loop.hpp) at once if a step brings it closer to the person than the last one.
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"

#include <vector>

namespace harc::manipulator_planner {

struct RetreatConfig {
  double lookback_s = 1.5;      ///< how far back along the travelled plan, plan time s
  double sample_s = 0.02;       ///< clearance samples along it, plan time s
  double min_gain_m = 0.02;     ///< a retreat gaining less clearance than this is not made
  double speed_fraction = 0.5;  ///< of the joint speed and acceleration limits
};
/// @throws InvalidArgument for values that are not positive and finite (fraction ≤ 1)
void validate(const RetreatConfig& config);

struct RetreatPath {
  std::vector<Joints> waypoints;  ///< from q(τ) back to the end; empty: no retreat
  double from_clearance_m = 0.0;  ///< to the person at q(τ)
  double to_clearance_m = 0.0;    ///< at the end
  double to_tau_s = 0.0;          ///< the end's time on the travelled plan
};

/// The path back from τ along `travelled` (see above). Empty waypoints when the person is not
/// given, nothing is gained by min_gain_m, or the way back touches the table or an obstacle.
/// @throws InvalidArgument (validate) for a bad config
RetreatPath retreat_path(const CollisionChecker& checker, const Trajectory& travelled, double tau,
                         const std::vector<Capsule>& person, const RetreatConfig& config);

/// The joint limits scaled for the retreat (speed and acceleration × speed_fraction).
JointLimits retreat_limits(const JointLimits& limits, const RetreatConfig& config);

}  // namespace harc::manipulator_planner
