#include "planning_graph.hpp"

#include "harc/manipulator_planner/edge_profile.hpp"
#include "harc/manipulator_planner/motion_bound.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace harc::manipulator_planner {

std::uint32_t PlanningGraph::add_node(const Joints& q) {
  const auto it = std::find(roadmap_.nodes.begin(), roadmap_.nodes.end(), q);
  if (it != roadmap_.nodes.end()) return static_cast<std::uint32_t>(it - roadmap_.nodes.begin());
  for (std::size_t i = 0; i < extra_.size(); ++i)
    if (extra_[i] == q) return static_cast<std::uint32_t>(roadmap_.nodes.size() + i);
  extra_.push_back(q);
  return static_cast<std::uint32_t>(roadmap_.nodes.size() + extra_.size() - 1);
}

bool PlanningGraph::connect(const Joints& start, const Joints& goal,
                            const StaticClearance& clearance, double start_margin,
                            double goal_margin, unsigned k, double min_progress_m,
                            std::string* why) {
  const Joints& lever = clearance.lever();
  start_ = add_node(start);
  goal_ = add_node(goal);
  auto link = [&](std::uint32_t n, double margin, const char* what) {
    if (n < roadmap_.nodes.size()) return true;  // already in the roadmap
    std::vector<std::pair<double, std::uint32_t>> by_distance;
    for (std::uint32_t i = 0; i < roadmap_.nodes.size(); ++i)
      by_distance.emplace_back(displacement_bound(lever, q(n), roadmap_.nodes[i]), i);
    const std::size_t take = std::min<std::size_t>(k, by_distance.size());
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<long>(take),
                      by_distance.end());
    bool any = false;
    unsigned linked = 0;
    for (std::size_t i = 0; i < take && linked < kEnoughLinks; ++i) {
      if (clearance.motion_valid(q(n), q(by_distance[i].second), margin, min_progress_m)) {
        extra_edges_.emplace_back(n, by_distance[i].second);
        any = true;
        ++linked;
      }
    }
    if (!any)
      *why = str("the ", what, " has no collision-free straight edge to its ", take,
                 " nearest roadmap nodes");
    return any;
  };
  if (start_ != goal_ &&
      clearance.motion_valid(start, goal, std::min(start_margin, goal_margin), min_progress_m))
    extra_edges_.emplace_back(start_, goal_);
  const bool direct = !extra_edges_.empty();
  const bool s = link(start_, start_margin, "start");
  const bool g = link(goal_, goal_margin, "goal");
  return direct || start_ == goal_ || (s && g);
}

void PlanningGraph::neighbours(std::uint32_t n, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (n < adjacency_.size()) out = adjacency_[n];
  for (const auto& [a, b] : extra_edges_) {
    if (a == n) out.push_back(b);
    if (b == n) out.push_back(a);
  }
}

double PlanningGraph::duration(std::uint32_t a, std::uint32_t b) const {
  return edge_profile(limits_, q(a), q(b)).duration;
}

std::vector<double> PlanningGraph::time_to_goal() const {
  std::vector<double> dist(size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[goal_] = 0.0;
  open.emplace(0.0, goal_);
  std::vector<std::uint32_t> next;
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > dist[n]) continue;
    neighbours(n, next);
    for (std::uint32_t m : next) {
      const double nd = d + duration(n, m);
      if (nd < dist[m]) {
        dist[m] = nd;
        open.emplace(nd, m);
      }
    }
  }
  return dist;
}

}  // namespace harc::manipulator_planner
