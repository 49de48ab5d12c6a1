#include "harc/manipulator_planner/replan_policy.hpp"

#include <algorithm>

namespace harc::manipulator_planner {

const char* to_string(ReplanReason r) {
  switch (r) {
    case ReplanReason::kNone: return "none";
    case ReplanReason::kNewForecast: return "new_forecast";
    case ReplanReason::kPlanUnsafe: return "plan_unsafe";
    case ReplanReason::kNoPlan: return "no_plan";
  }
  return "?";
}

TrajectoryCheck check_remaining(const Trajectory& plan, Time now, double hold_s,
                                const HumanTimeline& latest, const Joints& lever,
                                const CertifyOptions& options) {
  const double shift = to_seconds(plan.start - latest.zero());
  const double from = std::max(0.0, to_seconds(now - plan.start));
  const double to = std::max(from, plan.duration() + hold_s);
  return certify(plan, from, to, latest, lever, shift, options);
}

ReplanDecision decide_replan(const PlanInUse& plan, Time now, Time latest_forecast_stamp,
                             const HumanTimeline* latest, const Joints& lever, double hold_s) {
  ReplanDecision d;
  if (plan.trajectory == nullptr || plan.trajectory->knots.empty() ||
      (now - plan.trajectory->start > from_seconds(plan.trajectory->duration()) &&
       plan.trajectory->knots.back().q != plan.goal)) {
    d.reason = ReplanReason::kNoPlan;
    return d;
  }
  if (latest != nullptr) {
    const TrajectoryCheck c = check_remaining(*plan.trajectory, now, hold_s, *latest, lever);
    if (!c.safe) {
      d.reason = ReplanReason::kPlanUnsafe;
      d.unsafe_at = plan.trajectory->start + from_seconds(c.first_unsafe_t);
      return d;
    }
  }
  if (latest_forecast_stamp > plan.forecast_stamp) d.reason = ReplanReason::kNewForecast;
  return d;
}

}  // namespace harc::manipulator_planner
