#include "harc/manipulator_planner/baseline_planners.hpp"

#include "harc/manipulator_planner/time_parameterization.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

namespace harc::manipulator_planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool config_clear(const CollisionChecker& checker, const JointLimits& limits, const Joints& q,
                  const std::vector<Capsule>* human, double clearance_m) {
  if (!limits.contains(q)) return false;
  if (checker.distance_to_static(q).distance <= 0.0) return false;
  if (human && !human->empty() && checker.distance_to_human(q, *human).distance < clearance_m)
    return false;
  return true;
}

const std::vector<Capsule>* present_of(const PlanRequest& r) {
  return r.human && !r.human->present.empty() ? &r.human->present : nullptr;
}

PlanResult finish(PlanResult r, Clock::time_point t0, const CollisionChecker& checker,
                  const PlanRequest& request) {
  r.planning_time_s = seconds_since(t0);
  const auto* human = present_of(request);
  r.min_predicted_separation_m = human ? trajectory_clearance(checker, r.trajectory, *human)
                                       : std::numeric_limits<double>::infinity();
  return r;
}

}  // namespace

bool segment_clear(const CollisionChecker& checker, const JointLimits& limits, const Joints& a,
                   const Joints& b, const std::vector<Capsule>* human, double clearance_m) {
  for (const Joints& q : interpolate_segment(a, b))
    if (!config_clear(checker, limits, q, human, clearance_m)) return false;
  return true;
}

double trajectory_clearance(const CollisionChecker& checker, const Trajectory& trajectory,
                            const std::vector<Capsule>& human, double from_s, double step_s) {
  double best = std::numeric_limits<double>::infinity();
  if (human.empty() || trajectory.knots.empty()) return best;
  const double end = trajectory.duration();
  for (double t = std::min(from_s, end);; t = std::min(t + step_s, end)) {
    best = std::min(best, checker.distance_to_human(trajectory.at(t).q, human).distance);
    if (t >= end) break;
  }
  return best;
}

// ---- stop_and_go --------------------------------------------------------------------------

StopAndGoPlanner::StopAndGoPlanner(const Cell& cell, const CollisionChecker& checker)
    : cell_(cell), checker_(checker) {}

PlanResult StopAndGoPlanner::plan(const PlanRequest& request) {
  const auto t0 = Clock::now();
  const JointLimits& limits = cell_.arm.limits();
  PlanResult r;
  if (!config_clear(checker_, limits, request.start, nullptr, 0) ||
      !config_clear(checker_, limits, request.goal, nullptr, 0)) {
    r.status = PlanStatus::kInvalidInput;
    r.message = "start or goal outside the limits or in static collision";
    return finish(std::move(r), t0, checker_, request);
  }
  std::vector<Joints> path;
  if (segment_clear(checker_, limits, request.start, request.goal)) {
    path = {request.start, request.goal};
  } else if (segment_clear(checker_, limits, request.start, cell_.home) &&
             segment_clear(checker_, limits, cell_.home, request.goal)) {
    path = {request.start, cell_.home, request.goal};
  } else {
    r.status = PlanStatus::kNoSolution;
    r.message = "the straight line and the detour through home both meet the cell";
    return finish(std::move(r), t0, checker_, request);
  }
  r.status = PlanStatus::kSolved;
  r.trajectory = rest_to_rest(path, limits, request.now);
  return finish(std::move(r), t0, checker_, request);
}

// ---- rrt_current --------------------------------------------------------------------------

RrtCurrentPlanner::RrtCurrentPlanner(const Cell& cell, const CollisionChecker& checker,
                                     RrtConfig config)
    : cell_(cell), checker_(checker), config_(config) {
  static std::once_flag seeded;
  std::call_once(seeded, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(config_.seed);
  });
}

RrtCurrentPlanner::~RrtCurrentPlanner() = default;

PlanResult RrtCurrentPlanner::plan(const PlanRequest& request) {
  const auto t0 = Clock::now();
  const JointLimits& limits = cell_.arm.limits();
  const auto* human = present_of(request);
  PlanResult r;
  if (!config_clear(checker_, limits, request.start, nullptr, 0) ||
      !config_clear(checker_, limits, request.goal, nullptr, 0)) {
    r.status = PlanStatus::kInvalidInput;
    r.message = "start or goal outside the limits or in static collision";
    return finish(std::move(r), t0, checker_, request);
  }
  // The person too close to the start or over the goal: nothing to plan now; waiting (the
  // reactive layer holds the arm) is the safe choice until the skeleton changes.
  if (!config_clear(checker_, limits, request.start, human, config_.clearance_m) ||
      !config_clear(checker_, limits, request.goal, human, config_.clearance_m)) {
    r.status = PlanStatus::kWaitOnly;
    r.message = "the person is within the clearance of the start or the goal";
    r.trajectory = rest_to_rest({request.start}, limits, request.now);
    return finish(std::move(r), t0, checker_, request);
  }
  if (segment_clear(checker_, limits, request.start, request.goal, human, config_.clearance_m)) {
    r.status = PlanStatus::kSolved;
    r.trajectory = rest_to_rest({request.start, request.goal}, limits, request.now);
    return finish(std::move(r), t0, checker_, request);
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(6);
  ob::RealVectorBounds bounds(6);
  for (unsigned j = 0; j < 6; ++j) {
    const double lo = std::min(request.start[j], request.goal[j]) - config_.joint_margin_rad;
    const double hi = std::max(request.start[j], request.goal[j]) + config_.joint_margin_rad;
    bounds.setLow(j, std::max(lo, limits.min_position[j]));
    bounds.setHigh(j, std::min(hi, limits.max_position[j]));
  }
  space->setBounds(bounds);
  og::SimpleSetup setup(space);
  auto to_joints = [](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    Joints q{};
    for (unsigned j = 0; j < 6; ++j) q[j] = v->values[j];
    return q;
  };
  setup.setStateValidityChecker([&](const ob::State* s) {
    return config_clear(checker_, limits, to_joints(s), human, config_.clearance_m);
  });
  // OMPL's resolution is a fraction of the space's extent; pick the one giving ≤ the step.
  setup.getSpaceInformation()->setStateValidityCheckingResolution(
      std::min(0.5, kSegmentCheckStepRad / space->getMaximumExtent()));
  ob::ScopedState<> start(space), goal(space);
  for (unsigned j = 0; j < 6; ++j) {
    start[j] = request.start[j];
    goal[j] = request.goal[j];
  }
  setup.setStartAndGoalStates(start, goal);
  setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));
  const double budget = request.budget.count();
  const ob::PlannerStatus solved = setup.solve(ob::timedPlannerTerminationCondition(budget));
  if (solved != ob::PlannerStatus::EXACT_SOLUTION) {
    r.status = PlanStatus::kNoSolution;
    r.message = std::string("RRTConnect: ") + solved.asString();
    return finish(std::move(r), t0, checker_, request);
  }
  og::PathGeometric& path = setup.getSolutionPath();
  og::PathSimplifier simplifier(setup.getSpaceInformation());
  const double left = std::max(0.0, budget - seconds_since(t0));
  simplifier.simplify(path, left);
  std::vector<Joints> waypoints;
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    waypoints.push_back(to_joints(path.getState(i)));
  r.status = PlanStatus::kSolved;
  r.trajectory = rest_to_rest(waypoints, limits, request.now);
  return finish(std::move(r), t0, checker_, request);
}

}  // namespace harc::manipulator_planner
