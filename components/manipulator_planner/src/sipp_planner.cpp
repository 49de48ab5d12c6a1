#include "harc/manipulator_planner/sipp_planner.hpp"

#include "harc/manipulator_planner/edge_profile.hpp"
#include "harc/manipulator_planner/motion_bound.hpp"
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
#include <unordered_set>

namespace harc::manipulator_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct State {
  std::uint32_t node = 0;
  std::uint32_t interval = 0;
  double arrival = 0.0;
  double departure = 0.0;  ///< from the parent
  std::int64_t parent = -1;
  bool certified = false;  ///< the edge from the parent is proven safe at this departure
};

std::uint64_t pack(std::uint32_t node, std::uint32_t interval) {
  return (std::uint64_t{node} << 32) | interval;
}

bool finite_joints(const Joints& q) {
  return std::all_of(q.begin(), q.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

void validate(const SippOptions& o) {
  validate(o.timeline);
  HARC_THROW_UNLESS(o.departure_step_s > 0.0 && o.departure_step_s <= 10.0, o.departure_step_s);
  HARC_THROW_UNLESS(o.max_departure_tries >= 1 && o.max_departure_tries <= 1000,
                    o.max_departure_tries);
  HARC_THROW_UNLESS(o.goal_hold_s >= 0.0 && o.goal_hold_s <= 60.0, o.goal_hold_s);
  HARC_THROW_UNLESS(o.connect_neighbours >= 1 && o.connect_neighbours <= 100, o.connect_neighbours);
  HARC_THROW_UNLESS(o.static_margin_m >= 0.0, o.static_margin_m);
  HARC_THROW_UNLESS(o.max_expansions >= 1, o.max_expansions);
}

SippPlanner::SippPlanner(const Cell& cell, Roadmap roadmap, SippOptions options)
    : cell_(cell),
      static_(cell_),
      checker_(static_.checker()),
      roadmap_(std::move(roadmap)),
      options_(options),
      lever_(lever_arms(cell_.arm)),
      adjacency_(roadmap_.adjacency()) {
  validate(options_);
}

bool SippPlanner::shortcut_valid(const PlanningGraph& graph, std::uint32_t a, std::uint32_t b,
                                 double margin) {
  const std::size_t n = roadmap_.nodes.size();
  const bool cacheable = a < n && b < n;  // roadmap nodes: the same configurations every plan
  const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 33) |
                            (std::uint64_t{std::max(a, b)} << 1) | (margin > 0.0 ? 1U : 0U);
  if (cacheable) {
    const auto it = shortcut_cache_.find(key);
    if (it != shortcut_cache_.end()) return it->second;
  }
  const bool ok =
      static_.motion_valid(graph.q(a), graph.q(b), margin, options_.certify.min_progress_m);
  if (cacheable && shortcut_cache_.size() < kMaxShortcutCache) shortcut_cache_.emplace(key, ok);
  return ok;
}

PlanResult SippPlanner::plan(const PlanRequest& request) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  const double cpu_start = thread_cpu_seconds();
  stats_ = {};
  PlanResult result;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.planning_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    return result;
  };
  result.trajectory.start = request.now;

  if (!finite_joints(request.start) || !finite_joints(request.goal))
    return finish(PlanStatus::kInvalidInput, "start or goal is not finite");
  if (!cell_.arm.limits().contains(request.start) || !cell_.arm.limits().contains(request.goal))
    return finish(PlanStatus::kInvalidInput, "start or goal outside the joint limits");
  if (checker_.distance_to_static(request.start).distance <= 0.0)
    return finish(PlanStatus::kInvalidInput, "start touches the table or an obstacle");
  if (checker_.distance_to_static(request.goal).distance < options_.static_margin_m)
    return finish(PlanStatus::kInvalidInput,
                  str("goal within ", options_.static_margin_m, " m of the table or an obstacle"));

  std::optional<HumanTimeline> timeline;
  try {
    timeline.emplace(cell_.arm, request.human, request.now, options_.timeline);
  } catch (const InvalidArgument& e) {
    return finish(PlanStatus::kInvalidInput, str("prediction: ", e.what()));
  }

  PlanningGraph graph(roadmap_, adjacency_, cell_.arm.limits());
  std::string why;
  if (!graph.connect(request.start, request.goal, static_, 0.0, options_.static_margin_m,
                     options_.connect_neighbours, options_.certify.min_progress_m, &why))
    return finish(PlanStatus::kNoSolution, why);
  const std::vector<double> h = graph.time_to_goal();
  if (!std::isfinite(h[graph.start()]))
    return finish(PlanStatus::kNoSolution, "the goal is not connected to the start in the roadmap");

  // Safe intervals, computed when a node is first reached.
  std::vector<std::optional<std::vector<SafeInterval>>> intervals(graph.size());
  auto intervals_of = [&](std::uint32_t n) -> const std::vector<SafeInterval>& {
    if (!intervals[n]) {
      intervals[n] = timeline->safe_intervals(graph.q(n));
      ++stats_.interval_queries;
    }
    return *intervals[n];
  };

  // Holding the start: how long that is safe from now on (the fallback when no plan exists).
  const std::vector<SafeInterval>& start_intervals = intervals_of(graph.start());
  if (start_intervals.empty() || start_intervals.front().begin > 0.0)
    return finish(PlanStatus::kNoSolution,
                  str("the start is within ", options_.timeline.safety_margin_m,
                      " m of the predicted person now"));
  auto wait_only = [&](std::string message) {
    Trajectory& traj = result.trajectory;
    traj.knots.clear();
    const double hold = std::min(start_intervals.front().end,
                                 std::max(timeline->horizon(), options_.departure_step_s));
    traj.knots.push_back({0.0, request.start, {}});
    traj.knots.push_back({std::isfinite(hold) ? hold : 1.0, request.start, {}});
    const TrajectoryCheck c =
        certify(traj, 0.0, traj.duration(), *timeline, lever_, 0.0, options_.certify);
    result.min_predicted_separation_m = c.min_clearance_m;
    stats_.distance_queries = timeline->exact_queries();
    return finish(PlanStatus::kWaitOnly, std::move(message));
  };

  // Lazy evaluation (as in LazyPRM / lazy A*): a successor enters the open list with its
  // optimistic arrival (earliest departure, not yet certified); its edge is certified only
  // when it is popped, and if that departure fails, later ones are tried and the state goes
  // back with its true arrival. Optimistic arrivals are lower bounds, so the order stays
  // admissible, and edges towards states that are never popped cost nothing.
  std::vector<State> states;
  // Keyed by (node, interval) packed into 64 bits.
  std::unordered_map<std::uint64_t, double> best_certified;
  std::unordered_set<std::uint64_t> expanded;
  using Entry = std::tuple<double, std::int64_t>;  // f, state index (ties: first pushed)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto push = [&](State s) {
    const std::uint64_t key = pack(s.node, s.interval);
    if (expanded.count(key) != 0) return;
    const auto it = best_certified.find(key);
    if (it != best_certified.end() && it->second <= s.arrival) return;
    if (s.certified) best_certified[key] = s.arrival;
    states.push_back(s);
    open.emplace(s.arrival + h[s.node], static_cast<std::int64_t>(states.size() - 1));
  };
  push(State{graph.start(), 0, 0.0, 0.0, -1, true});

  std::vector<std::uint32_t> next;
  std::vector<TrajectoryKnot> edge_knots;
  std::optional<std::int64_t> reached;
  const double budget = request.budget.count();
  while (!open.empty()) {
    const auto [f, index] = open.top();
    open.pop();
    State s = states[static_cast<std::size_t>(index)];
    const std::uint64_t key = pack(s.node, s.interval);
    if (expanded.count(key) != 0) continue;
    if (thread_cpu_seconds() - cpu_start > budget)
      return wait_only(str("no plan within the ", budget * 1e3, " ms budget"));
    const SafeInterval here = intervals_of(s.node)[s.interval];
    if (!s.certified) {
      const State& parent = states[static_cast<std::size_t>(s.parent)];
      const SafeInterval from = intervals_of(parent.node)[parent.interval];
      const Joints& a = graph.q(parent.node);
      const Joints& b = graph.q(s.node);
      const EdgeProfile profile = edge_profile(cell_.arm.limits(), a, b);
      const double tau = profile.duration;
      std::optional<double> departure;
      double depart = s.departure;
      for (unsigned attempt = 0; attempt < options_.max_departure_tries; ++attempt) {
        if (depart > from.end || depart + tau >= here.end) break;
        edge_knots.clear();
        append_edge(profile, a, b, depart, edge_knots);
        Trajectory edge;
        edge.knots = edge_knots;
        ++stats_.edge_checks;
        if (certify(edge, depart, depart + tau, *timeline, lever_, 0.0, options_.certify).safe) {
          departure = depart;
          break;
        }
        depart += options_.departure_step_s;
      }
      if (!departure) continue;
      s.departure = *departure;
      s.arrival = *departure + tau;
      s.certified = true;
      if (*departure > states[static_cast<std::size_t>(index)].departure) {
        push(s);  // later than hoped: back into the queue with its true arrival
        continue;
      }
      states[static_cast<std::size_t>(index)] = s;
      const auto best = best_certified.find(key);
      if (best == best_certified.end() || s.arrival < best->second) best_certified[key] = s.arrival;
    }
    expanded.insert(key);
    if (s.node == graph.goal() && here.end >= s.arrival + options_.goal_hold_s) {
      reached = index;
      break;
    }
    if (++stats_.expansions > options_.max_expansions)
      return wait_only(str("no plan within ", options_.max_expansions, " expansions"));
    graph.neighbours(s.node, next);
    for (std::uint32_t m : next) {
      const double tau = graph.duration(s.node, m);
      const std::vector<SafeInterval>& target = intervals_of(m);
      for (std::uint32_t j = 0; j < target.size(); ++j) {
        const SafeInterval& iv = target[j];
        if (iv.end <= s.arrival + tau || iv.begin > here.end + tau) continue;
        const double depart = std::max(s.arrival, iv.begin - tau);
        push(State{m, j, depart + tau, depart, index, false});
      }
    }
  }
  stats_.distance_queries = timeline->exact_queries();
  if (!reached) return wait_only("no safe path to the goal in the roadmap and the prediction");

  // The chain of states, start first, as rest-to-rest edges with waits between them.
  std::vector<const State*> chain;
  for (std::int64_t i = *reached; i >= 0; i = states[static_cast<std::size_t>(i)].parent)
    chain.push_back(&states[static_cast<std::size_t>(i)]);
  std::reverse(chain.begin(), chain.end());
  std::vector<TrajectoryKnot>& knots = result.trajectory.knots;
  knots.push_back({0.0, graph.q(chain.front()->node), {}});
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const Joints& a = graph.q(chain[i - 1]->node);
    const Joints& b = graph.q(chain[i]->node);
    append_edge(edge_profile(cell_.arm.limits(), a, b), a, b, chain[i]->departure, knots);
  }

  // Shortcut: every stop costs an acceleration and a deceleration, so skip the nodes a
  // straight edge can skip (static check), then retime the shorter path greedily (earliest
  // certified departure per edge, waits inside the nodes' safe intervals); keep it only when
  // it arrives earlier.
  if (options_.shortcut && chain.size() > 2) {
    std::vector<std::uint32_t> path{chain.front()->node};
    for (std::size_t i = 0; i + 1 < chain.size();) {
      std::size_t j = chain.size() - 1;
      for (; j > i + 1; --j) {
        const double margin = i == 0 ? 0.0 : options_.static_margin_m;
        if (shortcut_valid(graph, chain[i]->node, chain[j]->node, margin)) break;
      }
      path.push_back(chain[j]->node);
      i = j;
    }
    if (path.size() < chain.size()) {
      std::vector<TrajectoryKnot> shorter{{0.0, graph.q(path.front()), {}}};
      double arrival = 0.0;
      bool ok = true;
      for (std::size_t e = 1; e < path.size() && ok; ++e) {
        const Joints& a = graph.q(path[e - 1]);
        const Joints& b = graph.q(path[e]);
        const EdgeProfile profile = edge_profile(cell_.arm.limits(), a, b);
        // The safe interval the arm waits in at a.
        double wait_until = -kInf;
        for (const SafeInterval& iv : intervals_of(path[e - 1]))
          if (iv.begin <= arrival && arrival < iv.end) wait_until = iv.end;
        ok = false;
        for (unsigned attempt = 0; attempt < options_.max_departure_tries; ++attempt) {
          const double depart = arrival + attempt * options_.departure_step_s;
          if (depart > wait_until) break;
          std::vector<TrajectoryKnot> edge_only;
          append_edge(profile, a, b, depart, edge_only);
          Trajectory edge;
          edge.knots = edge_only;
          ++stats_.edge_checks;
          if (certify(edge, depart, depart + profile.duration, *timeline, lever_, 0.0,
                      options_.certify)
                  .safe) {
            append_edge(profile, a, b, depart, shorter);
            arrival = depart + profile.duration;
            ok = true;
            break;
          }
        }
      }
      if (ok) {
        double hold_until = -kInf;
        for (const SafeInterval& iv : intervals_of(path.back()))
          if (iv.begin <= arrival && arrival < iv.end) hold_until = iv.end;
        ok = hold_until >= arrival + options_.goal_hold_s;
      }
      if (ok && arrival < result.trajectory.duration()) knots = std::move(shorter);
    }
  }
  // The whole plan once more, including the hold at the goal: its separation, and a guard.
  const double end = result.trajectory.duration() + options_.goal_hold_s;
  const TrajectoryCheck check =
      certify(result.trajectory, 0.0, end, *timeline, lever_, 0.0, options_.certify);
  result.min_predicted_separation_m = check.min_clearance_m;
  stats_.distance_queries = timeline->exact_queries();
  if (!check.safe) {
    result.trajectory.knots.clear();
    return wait_only(
        str("plan failed its final certification at t = ", check.first_unsafe_t, " s"));
  }
  return finish(PlanStatus::kSolved, "");
}

}  // namespace harc::manipulator_planner
