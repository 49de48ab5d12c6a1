#include "harc/manipulator_planner/thesis_planner.hpp"

#include "harc/manipulator_planner/edge_profile.hpp"
#include "planning_graph.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <tuple>
#include <unordered_map>

namespace harc::manipulator_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Node {
  std::uint32_t vertex = 0;
  std::int64_t step = 0;
  double cost = 0.0;
  std::int64_t parent = -1;
  std::int64_t depart_step = 0;  ///< when the arm left the parent's vertex
};

}  // namespace

void validate(const ThesisPlannerOptions& o) {
  validate(o.timeline);
  HARC_THROW_UNLESS(o.step_s > 0.0 && o.step_s <= 1.0, o.step_s);
  HARC_THROW_UNLESS(o.max_time_s > 0.0 && o.max_time_s <= 60.0, o.max_time_s);
  HARC_THROW_UNLESS(o.potential_weight >= 0.0, o.potential_weight);
  HARC_THROW_UNLESS(o.potential_range_m > 0.0, o.potential_range_m);
  HARC_THROW_UNLESS(o.goal_hold_s >= 0.0, o.goal_hold_s);
  HARC_THROW_UNLESS(o.connect_neighbours >= 1, o.connect_neighbours);
}

ThesisPlanner::ThesisPlanner(const Cell& cell, Roadmap roadmap, ThesisPlannerOptions options)
    : cell_(cell),
      static_(cell_),
      roadmap_(std::move(roadmap)),
      options_(options),
      adjacency_(roadmap_.adjacency()) {
  validate(options_);
}

PlanResult ThesisPlanner::plan(const PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  const double cpu_start = thread_cpu_seconds();
  expansions_ = 0;
  PlanResult result;
  result.trajectory.start = request.now;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.planning_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    return result;
  };
  const JointLimits& limits = cell_.arm.limits();
  for (const Joints* q : {&request.start, &request.goal})
    if (!std::all_of(q->begin(), q->end(), [](double v) { return std::isfinite(v); }) ||
        !limits.contains(*q))
      return finish(PlanStatus::kInvalidInput, "start or goal not finite or outside the limits");
  if (static_.checker().distance_to_static(request.start).distance <= 0.0 ||
      !static_.valid(request.goal, options_.static_margin_m))
    return finish(PlanStatus::kInvalidInput, "start or goal in static collision");

  std::optional<HumanTimeline> timeline;
  try {
    timeline.emplace(cell_.arm, request.human, request.now, options_.timeline);
  } catch (const InvalidArgument& e) {
    return finish(PlanStatus::kInvalidInput, str("prediction: ", e.what()));
  }
  PlanningGraph graph(roadmap_, adjacency_, limits);
  std::string why;
  if (!graph.connect(request.start, request.goal, static_, 0.0, options_.static_margin_m,
                     options_.connect_neighbours, 0.002, &why))
    return finish(PlanStatus::kNoSolution, why);
  const std::vector<double> h = graph.time_to_goal();
  if (!std::isfinite(h[graph.start()]))
    return finish(PlanStatus::kNoSolution, "the goal is not connected to the start");

  const double dt = options_.step_s;
  const auto last_step = static_cast<std::int64_t>(std::floor(options_.max_time_s / dt));
  const double margin = options_.timeline.safety_margin_m;
  // Clearance at q at the instant of `step` (memoised per vertex and step).
  std::unordered_map<std::uint64_t, double> memo;
  auto clearance_at = [&](std::uint32_t v, std::int64_t step, const Joints& q) {
    const std::uint64_t key = (std::uint64_t{v} << 32) ^ static_cast<std::uint64_t>(step);
    if (v != UINT32_MAX) {
      const auto it = memo.find(key);
      if (it != memo.end()) return it->second;
    }
    const std::size_t k = timeline->slot_at(static_cast<double>(step) * dt);
    const double c = k >= timeline->slots().size() ? 0.0 : timeline->clearance(q, k);
    if (v != UINT32_MAX) memo.emplace(key, c);
    return c;
  };
  auto potential = [&](double d) {
    if (d >= options_.potential_range_m) return 0.0;
    const double inv = 1.0 / std::max(d, 1e-3) - 1.0 / options_.potential_range_m;
    return 0.5 * inv * inv;
  };

  std::vector<Node> nodes;
  std::unordered_map<std::uint64_t, double> best;  // (vertex, step) → cost
  using Entry = std::tuple<double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto push = [&](Node n) {
    const std::uint64_t key = (std::uint64_t{n.vertex} << 32) ^ static_cast<std::uint64_t>(n.step);
    const auto it = best.find(key);
    if (it != best.end() && it->second <= n.cost) return;
    best[key] = n.cost;
    nodes.push_back(n);
    open.emplace(n.cost + h[n.vertex], static_cast<std::int64_t>(nodes.size() - 1));
  };
  if (clearance_at(graph.start(), 0, graph.q(graph.start())) < margin)
    return finish(PlanStatus::kNoSolution, "the start is within the margin of the person now");
  push(Node{graph.start(), 0, 0.0, -1, 0});
  const auto hold_steps = static_cast<std::int64_t>(std::ceil(options_.goal_hold_s / dt));
  std::vector<std::uint32_t> next;
  std::optional<std::int64_t> reached;
  while (!open.empty()) {
    const auto [f, index] = open.top();
    open.pop();
    const Node n = nodes[static_cast<std::size_t>(index)];
    const std::uint64_t key = (std::uint64_t{n.vertex} << 32) ^ static_cast<std::uint64_t>(n.step);
    if (best[key] < n.cost) continue;
    if (n.vertex == graph.goal()) {
      bool clear = true;
      for (std::int64_t s = 1; s <= hold_steps && clear; ++s)
        clear = n.step + s > last_step ||
                clearance_at(n.vertex, n.step + s, graph.q(n.vertex)) >= margin;
      if (clear) {
        reached = index;
        break;
      }
    }
    if (++expansions_ > options_.max_expansions ||
        thread_cpu_seconds() - cpu_start > request.budget.count())
      break;
    // Wait one step.
    if (n.step + 1 <= last_step) {
      const double c = clearance_at(n.vertex, n.step + 1, graph.q(n.vertex));
      if (c >= margin)
        push(Node{n.vertex, n.step + 1, n.cost + dt + options_.potential_weight * potential(c),
                  index, n.step + 1});
    }
    graph.neighbours(n.vertex, next);
    for (std::uint32_t m : next) {
      const Joints& a = graph.q(n.vertex);
      const Joints& b = graph.q(m);
      const EdgeProfile profile = edge_profile(limits, a, b);
      const auto steps = std::max<std::int64_t>(
          1, static_cast<std::int64_t>(std::ceil(profile.duration / dt - 1e-9)));
      if (n.step + steps > last_step) continue;
      Trajectory edge;
      append_edge(profile, a, b, 0.0, edge.knots);
      double cost = n.cost;
      bool ok = true;
      for (std::int64_t s = 1; s <= steps && ok; ++s) {
        const bool arrival = s == steps;
        const Joints q = edge.at(static_cast<double>(s) * dt).q;
        const double c = clearance_at(arrival ? m : UINT32_MAX, n.step + s, q);
        ok = c >= margin;
        cost += dt + options_.potential_weight * potential(c);
      }
      if (ok) push(Node{m, n.step + steps, cost, index, n.step});
    }
  }
  if (!reached) {
    // As SIPP: hold the start while that is clear (checked at the steps).
    std::int64_t s = 1;
    while (s <= last_step && clearance_at(graph.start(), s, request.start) >= margin) ++s;
    result.trajectory.knots = {{0.0, request.start, {}},
                               {std::max(dt, static_cast<double>(s - 1) * dt), request.start, {}}};
    return finish(PlanStatus::kWaitOnly, "no plan on the time-discretised graph");
  }
  std::vector<const Node*> chain;
  for (std::int64_t i = *reached; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent)
    chain.push_back(&nodes[static_cast<std::size_t>(i)]);
  std::reverse(chain.begin(), chain.end());
  std::vector<TrajectoryKnot>& knots = result.trajectory.knots;
  knots.push_back({0.0, graph.q(chain.front()->vertex), {}});
  for (std::size_t i = 1; i < chain.size(); ++i) {
    if (chain[i]->vertex == chain[i - 1]->vertex) continue;  // a wait: the next knot holds
    const Joints& a = graph.q(chain[i - 1]->vertex);
    const Joints& b = graph.q(chain[i]->vertex);
    append_edge(edge_profile(limits, a, b), a, b, static_cast<double>(chain[i]->depart_step) * dt,
                knots);
  }
  // Its separation from the prediction, sampled every 10 ms (not certified).
  double min_sep = kInf;
  for (double t = 0.0; t <= result.trajectory.duration(); t += 0.01) {
    const std::size_t k = timeline->slot_at(t);
    if (k < timeline->slots().size())
      min_sep = std::min(min_sep, timeline->clearance(result.trajectory.at(t).q, k));
  }
  result.min_predicted_separation_m = min_sep;
  return finish(PlanStatus::kSolved, "");
}

}  // namespace harc::manipulator_planner
