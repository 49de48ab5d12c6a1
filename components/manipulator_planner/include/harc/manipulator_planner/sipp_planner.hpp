#pragma once
// harc's arm planner: Safe Interval Path Planning (M. Phillips and M. Likhachev, "SIPP:
// Safe Interval Path Planning for Dynamic Environments", ICRA 2011) over the static roadmap
// (roadmap.hpp), against the predicted person (human_timeline.hpp).
//
// - A search state is (node, safe interval of that node); its g is the earliest arrival
//   time. From (n, i) arriving at t, an edge n → m of rest-to-rest duration τ
//   (edge_profile.hpp) departs at the earliest t_d ∈ [t, end of i] (waiting at n is safe
//   inside i) such that t_d + τ lies in a safe interval j of m and the whole traversal is
//   certified against the person (trajectory_check.hpp); departures are tried from the
//   earliest possible one in steps of departure_step_s, at most max_departure_tries per
//   (edge, interval).
// - h = the fastest static traversal time to the goal over the roadmap (Dijkstra from the
//   goal): admissible, since waiting only adds time.
// - Goal: the goal node reached in a safe interval that lasts at least goal_hold_s after
//   arrival (or without end).
// - The start and goal join the roadmap by straight edges to their connect_neighbours nearest
//   nodes (weighted joint distance) that are statically valid; the start may be closer than
//   the roadmap's static margin to the table (the arm is where it is) but not touching.
// - The plan stops at every roadmap node (each edge is a rest-to-rest trapezoid), which keeps
//   every joint within its speed and acceleration limits by construction.
// - Shortcut: the found path's nodes that a straight statically valid edge can skip are
//   skipped and the shorter path retimed (earliest certified departures); kept when it
//   arrives earlier. The static check of a shortcut between two roadmap nodes is the same
//   for every plan, so its answer is cached in the planner (at most kMaxShortcutCache
//   pairs): near the table the conservative advancement takes hundreds of FCL steps.
// - Without a solution within the budget or the search space: kWaitOnly holding the start for
//   as long as it is certified safe (at most the horizon), else kNoSolution.
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/human_timeline.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"
#include "harc/manipulator_planner/roadmap.hpp"
#include "harc/manipulator_planner/trajectory_check.hpp"

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace harc::manipulator_planner {

struct SippOptions {
  TimelineOptions timeline;
  CertifyOptions certify;
  double static_margin_m = 0.01;  ///< for the start and goal links (the roadmap's own margin)
  double departure_step_s = 0.1;
  unsigned max_departure_tries = 20;
  double goal_hold_s = 0.5;
  unsigned connect_neighbours = 10;
  std::size_t max_expansions = 20000;
  bool shortcut = true;  ///< skip roadmap nodes a straight edge can skip, then retime
};
/// @throws InvalidArgument for a non-positive step, a negative hold, 0 neighbours
void validate(const SippOptions& options);

struct SearchStats {
  std::size_t expansions = 0;
  std::size_t edge_checks = 0;       ///< traversals certified (safe or not)
  std::size_t interval_queries = 0;  ///< nodes whose safe intervals were computed
  std::size_t distance_queries = 0;  ///< clearance calls answered by FCL
};

class PlanningGraph;

class SippPlanner : public MotionPlanner {
 public:
  SippPlanner(const Cell& cell, Roadmap roadmap, SippOptions options = {});
  const char* name() const override { return "harc_sipp"; }
  PlanResult plan(const PlanRequest& request) override;

  const SippOptions& options() const { return options_; }
  const Roadmap& roadmap() const { return roadmap_; }
  const SearchStats& last_stats() const { return stats_; }

 private:
  bool shortcut_valid(const PlanningGraph& graph, std::uint32_t a, std::uint32_t b, double margin);
  static constexpr std::size_t kMaxShortcutCache = 1'000'000;

  Cell cell_;
  StaticClearance static_;
  const CollisionChecker& checker_;
  Roadmap roadmap_;
  SippOptions options_;
  Joints lever_{};
  std::vector<std::vector<std::uint32_t>> adjacency_;
  SearchStats stats_;
  std::unordered_map<std::uint64_t, bool> shortcut_cache_;
};

}  // namespace harc::manipulator_planner
