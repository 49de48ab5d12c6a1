#pragma once
// The roadmap with one query's start and goal joined to it (shared by the SIPP and the
// thesis planners): neighbours, rest-to-rest edge durations and the static time-to-goal
// heuristic. Internal to the library.
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/roadmap.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace harc::manipulator_planner {

class PlanningGraph {
 public:
  PlanningGraph(const Roadmap& roadmap, const std::vector<std::vector<std::uint32_t>>& adjacency,
                const JointLimits& limits)
      : roadmap_(roadmap), adjacency_(adjacency), limits_(limits) {}

  /// Joins start and goal (a configuration equal to a node is that node): each to the first
  /// kEnoughLinks of its k nearest nodes that a statically valid straight edge reaches
  /// (nearest first; the static checks of these edges were 84 % of a replan's CPU time when
  /// all k were tried, the arm being near the table at the locations). False, with the
  /// reason, when either has no statically valid edge into the roadmap.
  static constexpr unsigned kEnoughLinks = 3;
  bool connect(const Joints& start, const Joints& goal, const StaticClearance& clearance,
               double start_margin, double goal_margin, unsigned k, double min_progress_m,
               std::string* why);

  std::uint32_t start() const { return start_; }
  std::uint32_t goal() const { return goal_; }
  std::size_t size() const { return roadmap_.nodes.size() + extra_.size(); }
  const Joints& q(std::uint32_t n) const {
    return n < roadmap_.nodes.size() ? roadmap_.nodes[n] : extra_[n - roadmap_.nodes.size()];
  }
  /// The nodes sharing an edge with n (cleared first).
  void neighbours(std::uint32_t n, std::vector<std::uint32_t>& out) const;
  /// Fastest rest-to-rest traversal time of a → b.
  double duration(std::uint32_t a, std::uint32_t b) const;
  /// Static fastest time from every node to the goal (+inf when not connected).
  std::vector<double> time_to_goal() const;

 private:
  std::uint32_t add_node(const Joints& q);
  const Roadmap& roadmap_;
  const std::vector<std::vector<std::uint32_t>>& adjacency_;
  const JointLimits& limits_;
  std::vector<Joints> extra_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> extra_edges_;
  std::uint32_t start_ = 0, goal_ = 0;
};

}  // namespace harc::manipulator_planner
