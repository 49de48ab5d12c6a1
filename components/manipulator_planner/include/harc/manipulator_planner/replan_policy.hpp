#pragma once
// When to replan, as plain functions of the current plan and the latest prediction (the
// component calls them on every forecast and every control tick; time passed in):
// - a forecast newer than the one the plan was made against arrived (kNewForecast);
// - the part of the plan still to run is no longer certified safe against the latest
//   prediction (kPlanUnsafe, with the first unsafe instant), checked with certify();
// - there is no plan, or it has run out before the goal (kNoPlan).
#include "harc/manipulator_planner/human_timeline.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"
#include "harc/manipulator_planner/trajectory_check.hpp"

#include <harc/base/time.hpp>

namespace harc::manipulator_planner {

enum class ReplanReason { kNone, kNewForecast, kPlanUnsafe, kNoPlan };
const char* to_string(ReplanReason r);

struct ReplanDecision {
  ReplanReason reason = ReplanReason::kNone;
  bool replan() const { return reason != ReplanReason::kNone; }
  /// For kPlanUnsafe: when (clock time) the plan would first come too close.
  Time unsafe_at;
};

struct PlanInUse {
  const Trajectory* trajectory = nullptr;  ///< nullptr: none
  Joints goal{};
  Time forecast_stamp;  ///< of the forecast it was planned against (zero: none)
};

/// The certification of `plan` from `now` to its end (plus `hold_s` at its last knot) against
/// `latest` (any zero time; shifts are taken care of).
TrajectoryCheck check_remaining(const Trajectory& plan, Time now, double hold_s,
                                const HumanTimeline& latest, const Joints& lever,
                                const CertifyOptions& options = {});

/// The decision above; `latest` may be nullptr (no prediction: only kNoPlan applies).
ReplanDecision decide_replan(const PlanInUse& plan, Time now, Time latest_forecast_stamp,
                             const HumanTimeline* latest, const Joints& lever, double hold_s = 0.5);

}  // namespace harc::manipulator_planner
