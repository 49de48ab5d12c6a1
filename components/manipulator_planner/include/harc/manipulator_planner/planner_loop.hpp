#pragma once
// The manipulator planner's control loop, DDS-free (the component and planner_scenario both
// drive it): a pick-and-place task loop over the cell's robot locations, one MotionPlanner
// (harc, thesis or a baseline), the TrajectoryExecutor under speed and separation
// monitoring, and the staleness rules of issue 15, with time passed in:
//
// - joint states older than joint_state_timeout_s (or none yet): no setpoint (stop
//   commanding; the bridge's command timeout stops the arm); when they come back the loop
//   holds the actual position and plans again from there;
// - skeleton older than skeleton_timeout_s, or the person lost: the last seen pose, its
//   capsules inflated by v_h · (age − timeout) (the person may have moved that far, capped
//   at max_stale_inflation_m), is what the reactive layer keeps its distance from;
// - forecast older than forecast_timeout_s (or the skeleton stale): planners that use the
//   forecast get the present capsules only, and the mode is reactive instead of proactive.
//
// Re-planning (PlannerTraits::replans_on_human), at most every replan_period_s:
// - forecast planners (uses_forecast): at each new forecast the rest of the plan, from τ to
//   its end plus the dwell, is certified (trajectory_check.hpp) against the new prediction
//   with S_p at rest as the margin (the planners plan with planning_clearance, larger by
//   SsmConfig::planning_band_m: hysteresis).
//   While it is certified the plan is kept (hysteresis: a safe plan is never replaced, which
//   is what stops halt-and-replan storms). When it is not, the loop re-plans from the
//   plan's next rest knot (every roadmap node of a SIPP or thesis plan is one), which the
//   arm reaches on the current plan before the first unsafe instant (at least
//   junction_guard_s before): the new plan is spliced there (TrajectoryExecutor::splice), so
//   position and velocity stay continuous and the arm does not stop for it. Only when no
//   rest knot comes first (or no plan is found from it) does the arm brake on its path and
//   plan from where it stops (replan_halts). After a halt, the next one waits for
//   halt_hold_off_s (the reactive layer keeps the distance meanwhile).
// - rrt_current: at a new skeleton, the rest of the plan closer than clearance_m to the
//   present capsules makes the arm brake and re-plan (it has no prediction to splice
//   against; a rest-to-rest plan starts at rest).
//
// Retreat (PlannerTraits::retreats): when the arm is at rest (a protective stop, a wait, a
// dwell) and the person's present capsules come within S_p at rest of it, the arm backs
// away along the plan it came by (retreat.hpp), at most every retry_period_s; a dwell is
// given up (the leg is driven again afterwards). The retreat is braked as soon as a step
// brings the arm closer to the person than the step before; after it the loop plans the leg
// again from where the arm is.
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/human_model.hpp"
#include "harc/manipulator_planner/human_timeline.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"
#include "harc/manipulator_planner/retreat.hpp"
#include "harc/manipulator_planner/trajectory_executor.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace harc::manipulator_planner {

enum class PlannerMode : std::uint8_t { kIdle = 0, kProactive = 1, kReactive = 2, kStopped = 3 };
const char* to_string(PlannerMode m);

struct PlannerTraits {
  bool uses_forecast = false;     ///< plans against the forecast occupancy (harc, thesis)
  bool replans_on_human = false;  ///< re-plans when the person makes the plan unsafe
  bool retreats = false;          ///< backs away from a person inside S_p at rest
};

/// One motion of the task loop: to a robot location's joints.
struct TaskLeg {
  std::string location;
  LocationKind kind = LocationKind::kPick;
  Joints goal{};
};

/// The cell's pick and place locations as a loop: each pick followed by a place, the places
/// taken in turn (thesis cell: tray → output, tray → shared fixture, …).
/// @throws ConfigError when the cell has no robot pick or no robot place location
std::vector<TaskLeg> default_task_loop(const Cell& cell);

/// The timeline options forecast planners plan with (`planning`: planning_clearance) and the
/// loop re-certifies with (S_p at rest), both from `ssm` (speed_separation.hpp).
TimelineOptions forecast_timeline_options(const SsmConfig& ssm, bool planning);

struct PlannerLoopConfig {
  SsmConfig ssm;
  HumanModelConfig human;
  double joint_state_timeout_s = 0.1;
  double skeleton_timeout_s = 0.2;
  double forecast_timeout_s = 0.3;
  double max_stale_inflation_m = 1.0;
  double replan_period_s = 0.2;   ///< at most one re-plan check per this period
  double retry_period_s = 0.1;    ///< after a plan that found no motion
  double clearance_m = 0.25;      ///< rrt_current's plan is unsafe below this
  double junction_guard_s = 0.1;  ///< a splice junction comes this long before the danger
  double halt_hold_off_s = 1.0;   ///< between two halts for re-planning
  double dwell_s = 0.3;           ///< at a location (gripper open/close)
  double goal_tolerance_rad = 1e-3;
  std::chrono::duration<double> plan_budget{0.05};
  RetreatConfig retreat;
};

struct LoopStatus {
  PlannerMode mode = PlannerMode::kIdle;
  double plan_time_s = 0.0;                 ///< wall clock of the last plan
  double min_predicted_separation_m = 0.0;  ///< of the plan being followed
  double separation_m = 0.0;  ///< arm (setpoint) to the person's capsules now; inf = none
  double protective_m = 0.0;  ///< S_p now
  double ssm_scale = 1.0;
  std::string leg;        ///< location of the current leg
  bool dwelling = false;  ///< at a location, gripper working
  std::int64_t legs_completed = 0, plans = 0, plan_failures = 0, replan_halts = 0;
  std::int64_t replan_splices = 0;   ///< re-plans continued from a rest knot, no stop
  std::int64_t retreats = 0;         ///< retreats begun
  std::int64_t retreats_braked = 0;  ///< of those, braked because the arm came closer
};

struct LoopOutput {
  std::optional<Joints> setpoint;  ///< nullopt: do not command (joint states stale)
  LoopStatus status;
  std::optional<Trajectory> new_plan;  ///< a plan adopted in this step (for display)
};

class PlannerLoop {
 public:
  /// Keeps references to cell, checker and planner; they must outlive the loop.
  /// @throws ConfigError (default_task_loop) for a cell without pick and place locations
  PlannerLoop(const Cell& cell, const CollisionChecker& checker, MotionPlanner& planner,
              PlannerTraits traits, PlannerLoopConfig config);

  /// Replaces the task loop (empty: the cell's default loop) at the next step: a motion in
  /// progress brakes on its path, then the loop plans to the new first leg. The legs repeat.
  void set_tasks(std::vector<TaskLeg> legs);
  void on_joint_state(Time stamp, const Joints& q);
  /// `tracked` = false: the person is lost (the pose is not used).
  void on_skeleton(Time stamp, const ObservedSkeleton& skeleton, bool tracked);
  /// @throws InvalidArgument (build_occupancy) for a malformed forecast; nothing is kept
  void on_forecast(const SkeletonForecast& forecast);

  /// One control step at `now`, `dt` s after the previous one.
  LoopOutput step(Time now, double dt);

  const std::vector<double>& plan_latencies_s() const { return latencies_; }
  const ExecutorCounters& executor_counters() const { return executor_.counters(); }
  /// The person's capsules the reactive layer uses now (empty: none seen yet).
  const std::vector<Capsule>& person_capsules() const { return person_; }

 private:
  void update_person(Time now);
  void plan_leg(Time now, LoopStatus* status, std::optional<Trajectory>* adopted);
  HumanOccupancy occupancy_now(Time now) const;
  bool remaining_plan_unsafe() const;
  /// Forecast planners: certify the rest of the plan; splice or halt when it fails.
  void check_forecast_plan(Time now, LoopStatus* status, std::optional<Trajectory>* adopted);
  void halt_for_replan(Time now, LoopStatus* status);
  /// Starts, checks or brakes a retreat (see above).
  void retreat_if_reached(Time now, LoopStatus* status);

  const Cell& cell_;
  const CollisionChecker& checker_;
  MotionPlanner& planner_;
  PlannerTraits traits_;
  PlannerLoopConfig config_;
  TrajectoryExecutor executor_;
  std::vector<TaskLeg> legs_;
  std::optional<std::vector<TaskLeg>> pending_legs_;
  std::size_t leg_ = 0;

  std::optional<Time> joints_stamp_;
  Joints joints_{};
  bool commanding_ = false;  // false until joint states arrive, and after they went stale

  std::optional<Time> skeleton_stamp_;
  ObservedSkeleton skeleton_;
  bool person_tracked_ = false;
  bool person_seen_ = false;              // a tracked skeleton arrived at least once
  std::optional<Time> skeleton_checked_;  // skeleton stamp of the last re-plan check
  std::optional<SkeletonForecast> forecast_;
  std::vector<Capsule> person_;
  bool forecast_fresh_ = false;

  bool halting_for_replan_ = false;
  std::optional<Time> last_halt_;
  std::optional<Time> forecast_checked_;  // stamp of the forecast the plan was last checked on
  Joints lever_{};
  std::optional<Time> dwell_until_;
  std::optional<Time> next_attempt_;
  std::optional<Time> last_check_;
  LoopStatus status_;
  std::vector<double> latencies_;
  // The plan last followed (not a retreat) and where on it the arm is, for retreats.
  std::optional<Trajectory> travelled_;
  double travelled_tau_ = 0.0;
  std::optional<Time> next_retreat_check_;
  Joints previous_setpoint_{};
};

}  // namespace harc::manipulator_planner
