#pragma once
// The contract every arm planner meets (harc's SIPP planner, the thesis's PRM + time-variant
// A*, and the scenario's baselines), in the manner of OMPL's small planner interface: one
// call, expected failures as status values, time passed in.
//
// A plan is a time-parameterised joint trajectory: knots (t, q, q̇) with t in seconds after
// the plan's start; between knots the motion is the cubic Hermite interpolation of the two
// knots, which a conforming planner keeps within the arm's speed and acceleration limits.

#include <chrono>
#include <string>
#include <vector>

#include <harc/base/time.hpp>

#include "harc/manipulator_planner/human_model.hpp"
#include "harc/manipulator_planner/ur5e_kinematics.hpp"

namespace harc::manipulator_planner {

struct TrajectoryKnot {
  double t = 0.0;  ///< s after Trajectory::start
  Joints q{};      ///< rad
  Joints qd{};     ///< rad/s
};

struct Trajectory {
  Time start;                         ///< when knot t = 0 is to be executed
  std::vector<TrajectoryKnot> knots;  ///< t strictly increasing; empty = no motion

  double duration() const { return knots.empty() ? 0.0 : knots.back().t; }
  /// Position and velocity at `t` s after start (Hermite between knots; held before the
  /// first and after the last knot).
  TrajectoryKnot at(double t) const;
};

enum class PlanStatus {
  kSolved,        ///< trajectory reaches the goal
  kWaitOnly,      ///< no safe motion now; the trajectory holds the start (waiting is safe)
  kNoSolution,    ///< the goal is unreachable within the budget
  kInvalidInput,  ///< start or goal outside limits or in static collision
};
const char* to_string(PlanStatus s);

struct PlanRequest {
  Joints start{};
  Joints goal{};
  Time now;  ///< plan start; the human occupancy's stamp is in the same clock
  /// The predicted person (observed capsules + weighted hypotheses); nullptr = no person.
  const HumanOccupancy* human = nullptr;
  /// Planning budget in CPU time of the calling thread (thread_cpu_seconds()): on a core of
  /// its own that is the wall clock; on a loaded machine it keeps what a planner finds
  /// independent of the load (planner_scenario runs on simulated time), while the wall
  /// latency, PlanResult::planning_time_s, shows the load.
  std::chrono::duration<double> budget{0.05};
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoSolution;
  Trajectory trajectory;
  std::string message;                      ///< why, when not solved
  double planning_time_s = 0.0;             ///< wall clock spent
  double min_predicted_separation_m = 0.0;  ///< along the plan, against the prediction used
};

/// CPU time consumed by the calling thread, s (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_seconds();

class MotionPlanner {
 public:
  virtual ~MotionPlanner() = default;
  virtual const char* name() const = 0;
  /// Plans from request.start to request.goal. Never throws for expected failures.
  virtual PlanResult plan(const PlanRequest& request) = 0;
};

}  // namespace harc::manipulator_planner
