#pragma once
// The two baselines a cell integrator would use today (issue 15), as MotionPlanners:
//
// - StopAndGoPlanner ("stop_and_go"): the straight joint-space line from start to goal
//   (through home when the line meets the table or an obstacle), rest-to-rest trapezoidal
//   within the limits (time_parameterization.hpp). It ignores the person: the reactive
//   layer (speed and separation monitoring) alone keeps the distance.
// - RrtCurrentPlanner ("rrt_current"): OMPL's RRTConnect (Kuffner & LaValle 2000) in joint
//   space against the static cell and the person's current skeleton only
//   (PlanRequest::human->present, kept `clearance_m` away), shortcut by OMPL's path
//   simplifier, then rest-to-rest. The caller re-plans when the skeleton changes and the
//   remaining plan no longer keeps the clearance (remaining_plan_clear()).
//
// Motion checks sample every segment at kSegmentCheckStepRad.
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"

#include <cstdint>
#include <memory>

namespace harc::manipulator_planner {

/// True when every configuration on the straight segment a–b is within the limits and
/// clear of the static cell, and (when `human` is given) at least `clearance_m` from it.
bool segment_clear(const CollisionChecker& checker, const JointLimits& limits, const Joints& a,
                   const Joints& b, const std::vector<Capsule>* human = nullptr,
                   double clearance_m = 0.0);

/// Smallest distance between the arm and `human` along `trajectory` from τ = `from_s` on,
/// sampled every `step_s` s; +inf without capsules.
double trajectory_clearance(const CollisionChecker& checker, const Trajectory& trajectory,
                            const std::vector<Capsule>& human, double from_s = 0.0,
                            double step_s = 0.05);

class StopAndGoPlanner final : public MotionPlanner {
 public:
  /// Keeps references to both; they must outlive the planner.
  StopAndGoPlanner(const Cell& cell, const CollisionChecker& checker);
  const char* name() const override { return "stop_and_go"; }
  PlanResult plan(const PlanRequest& request) override;

 private:
  const Cell& cell_;
  const CollisionChecker& checker_;
};

struct RrtConfig {
  /// Kept from the current skeleton's capsules: above the reactive layer's S_p at rest
  /// (0.22 m with the default SsmConfig), so that the plan leaves the arm room to move.
  double clearance_m = 0.30;
  /// Each joint is searched within [min(start, goal) − margin, max(start, goal) + margin]
  /// (and the limits): the ±360° ranges would make the space 2^6 times larger for nothing.
  double joint_margin_rad = 1.2;
  std::uint32_t seed = 1;  ///< OMPL's global seed, set once per process (OMPL's rule)
};

class RrtCurrentPlanner final : public MotionPlanner {
 public:
  RrtCurrentPlanner(const Cell& cell, const CollisionChecker& checker, RrtConfig config = {});
  ~RrtCurrentPlanner() override;
  const char* name() const override { return "rrt_current"; }
  PlanResult plan(const PlanRequest& request) override;
  const RrtConfig& config() const { return config_; }

 private:
  const Cell& cell_;
  const CollisionChecker& checker_;
  RrtConfig config_;
};

}  // namespace harc::manipulator_planner
