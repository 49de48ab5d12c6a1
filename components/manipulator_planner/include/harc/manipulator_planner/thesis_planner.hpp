#pragma once
// The thesis's planner (ch. 5.4; digest in shared/reference/algorithms.md §4) as a second
// MotionPlanner, for comparison with SIPP: the same PRM roadmap, searched by a time-variant
// A* over a time-discretised graph, with a potential-field term in the cost.
//
// - States (node, k) at time k·Δt. Actions: wait one step (the node must be clear of the
//   predicted person at (k+1)·Δt), or traverse an edge at its fastest rest-to-rest profile,
//   taking ⌈τ/Δt⌉ steps, checked at every Δt along the way and at arrival. Checks happen at
//   the discrete instants only (as in the thesis's and Hüppi et al.'s temporal PRM); nothing
//   is proven between them, which is the difference SIPP's certified edges make.
// - Cost: time + potential_weight · Σ over the visited instants of Khatib's repulsive
//   potential U(d) = ½ (1/d − 1/d₀)² for d < d₀ (0 beyond), d the clearance to the counted
//   hypotheses (O. Khatib, "Real-time obstacle avoidance for manipulators and mobile robots",
//   IJRR 1986): paths that pass close to the predicted person cost more.
// - h: the static fastest time to the goal (as in SIPP), admissible since U ≥ 0.
// - Goal: the goal node, clear for goal_hold_s more at every step.
// The same prediction model as SIPP (human_timeline.hpp) and the same output form.
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/human_timeline.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"
#include "harc/manipulator_planner/roadmap.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace harc::manipulator_planner {

struct ThesisPlannerOptions {
  TimelineOptions timeline;
  double step_s = 0.1;             ///< Δt of the time-discretised graph
  double max_time_s = 10.0;        ///< plans end before this (s after the request)
  double potential_weight = 0.05;  ///< s of cost per unit of potential
  double potential_range_m = 0.3;  ///< d₀
  double static_margin_m = 0.01;
  double goal_hold_s = 0.5;
  unsigned connect_neighbours = 10;
  std::size_t max_expansions = 50000;
};
/// @throws InvalidArgument for a step outside (0, 1] s, non-positive horizon or range, a
///         negative weight
void validate(const ThesisPlannerOptions& options);

class ThesisPlanner : public MotionPlanner {
 public:
  ThesisPlanner(const Cell& cell, Roadmap roadmap, ThesisPlannerOptions options = {});
  const char* name() const override { return "thesis_tv_astar"; }
  PlanResult plan(const PlanRequest& request) override;
  std::size_t last_expansions() const { return expansions_; }

 private:
  Cell cell_;
  StaticClearance static_;
  Roadmap roadmap_;
  ThesisPlannerOptions options_;
  std::vector<std::vector<std::uint32_t>> adjacency_;
  std::size_t expansions_ = 0;
};

}  // namespace harc::manipulator_planner
