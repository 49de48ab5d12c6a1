#include "harc/walker_arbitration/roadmap.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <random>

#include <ompl/base/PlannerData.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>

#include "harc/base/check.hpp"
#include "harc/base/error.hpp"

namespace harc::walker_arbitration {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

double distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

/// Uniform samples over the map's bounding box from the roadmap's own generator (OMPL's
/// samplers draw from its process-wide seed sequence, which only seeds once per process).
class SeededSampler : public ob::ValidStateSampler {
 public:
  SeededSampler(const ob::SpaceInformation* si, double x0, double y0, double x1, double y1,
                std::uint32_t seed)
      : ValidStateSampler(si), x0_(x0), y0_(y0), dx_(x1 - x0), dy_(y1 - y0), rng_(seed) {
    name_ = "harc_seeded_uniform";
  }
  bool sample(ob::State* state) override {
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    for (unsigned i = 0; i < attempts_; ++i) {
      s->values[0] = x0_ + dx_ * unit();
      s->values[1] = y0_ + dy_ * unit();
      if (si_->isValid(state)) return true;
    }
    return false;
  }
  bool sampleNear(ob::State* state, const ob::State* /*near*/, double /*distance*/) override {
    return sample(state);
  }

 private:
  /// [0, 1) from the top 53 bits: the same numbers with any standard library.
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double x0_, y0_, dx_, dy_;
  std::mt19937_64 rng_;
};

/// PRM with a linear nearest-neighbour search: exact and deterministic (the default GNAT picks
/// its pivots from OMPL's process-wide RNG). PRM sets the distance function only on the
/// structure it makes itself, hence the subclass.
class LinearPrm : public og::PRM {
 public:
  LinearPrm(const ob::SpaceInformationPtr& si, unsigned neighbours) : PRM(si) {
    nn_ = std::make_shared<ompl::NearestNeighborsLinear<Vertex>>();
    nn_->setDistanceFunction(
        [this](const Vertex a, const Vertex b) { return distanceFunction(a, b); });
    setMaxNearestNeighbors(neighbours);  // the k-nearest strategy over nn_
  }
};

}  // namespace

MapBox map_box(const OccupancyMap& map) {
  const MapGeometry& g = map.geometry();
  const double c = std::cos(g.origin.theta), s = std::sin(g.origin.theta);
  const double w = g.width * g.resolution, h = g.height * g.resolution;
  MapBox box{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, {w, 0.0}, {0.0, h}, {w, h}}) {
    const double x = g.origin.x + c * u - s * v, y = g.origin.y + s * u + c * v;
    box.x0 = std::min(box.x0, x), box.x1 = std::max(box.x1, x);
    box.y0 = std::min(box.y0, y), box.y1 = std::max(box.y1, y);
  }
  return box;
}

bool clear_at(const OccupancyMap& map, Point2 p, double clearance) {
  return map.free_at(p) && !map.dangerous_at(p) && map.clearance_at(p) >= clearance;
}

bool clear_segment(const OccupancyMap& map, Point2 a, Point2 b, double clearance) {
  const double step = 0.5 * map.resolution();
  const int n = std::max(1, static_cast<int>(std::ceil(distance(a, b) / step)));
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    if (!clear_at(map, {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)}, clearance)) return false;
  }
  return true;
}

Roadmap build_roadmap(const OccupancyMap& map, const RoadmapOptions& options) {
  HARC_THROW_UNLESS(options.density > 0.0 && std::isfinite(options.density), options.density);
  HARC_THROW_UNLESS(options.clearance > 0.0 && std::isfinite(options.clearance), options.clearance);
  HARC_THROW_UNLESS(options.neighbours >= 1, options.neighbours);

  Roadmap roadmap;
  roadmap.options = options;
  std::size_t valid_cells = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.is_free({x, y}) && !map.is_dangerous({x, y}) &&
          map.clearance({x, y}) >= options.clearance)
        ++valid_cells;
  roadmap.free_area_m2 = static_cast<double>(valid_cells) * map.resolution() * map.resolution();
  const double wanted = std::round(options.density * roadmap.free_area_m2);
  if (wanted > static_cast<double>(options.max_nodes))
    throw ConfigError(str(map.source(), ": the roadmap would need ", wanted, " nodes (",
                          roadmap.free_area_m2, " m² at ", options.density,
                          " nodes/m²), more than the bound of ", options.max_nodes));
  const auto node_count = static_cast<unsigned long>(wanted);
  if (node_count == 0) {
    roadmap.adjacency.clear();
    return roadmap;
  }

  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const MapBox box = map_box(map);
  const double x0 = box.x0, y0 = box.y0, x1 = box.x1, y1 = box.y1;
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, x0), bounds.setHigh(0, x1), bounds.setLow(1, y0), bounds.setHigh(1, y1);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const double clearance = options.clearance;
  si->setStateValidityChecker([&map, clearance](const ob::State* state) {
    const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    return clear_at(map, {s->values[0], s->values[1]}, clearance);
  });
  // Motions are checked every half cell, the spacing clear_segment uses.
  si->setStateValidityCheckingResolution(0.5 * map.resolution() / space->getMaximumExtent());
  const std::uint32_t seed = options.seed;
  si->setValidStateSamplerAllocator([=](const ob::SpaceInformation* s) {
    return std::make_shared<SeededSampler>(s, x0, y0, x1, y1, seed);
  });
  si->setup();

  LinearPrm prm(si, static_cast<unsigned>(options.neighbours));
  prm.setProblemDefinition(std::make_shared<ob::ProblemDefinition>(si));
  prm.setup();
  // growRoadmap samples one valid state per loop and adds it as a milestone; the condition
  // counts them, so the roadmap has exactly node_count nodes whatever the machine's speed.
  // A sampler that finds no valid state in its attempts adds nothing; the iteration bound
  // keeps a pathological map from spinning forever.
  unsigned long loops = 0;
  const unsigned long max_loops = 100 * node_count + 1000;
  prm.growRoadmap(ob::PlannerTerminationCondition(
      [&] { return prm.milestoneCount() >= node_count || ++loops > max_loops; }));

  ob::PlannerData data(si);
  prm.getPlannerData(data);
  const unsigned n = data.numVertices();
  roadmap.nodes.reserve(n);
  for (unsigned i = 0; i < n; ++i) {
    const auto* s = data.getVertex(i).getState()->as<ob::RealVectorStateSpace::StateType>();
    roadmap.nodes.push_back({s->values[0], s->values[1]});
  }
  roadmap.adjacency.assign(n, {});
  for (unsigned i = 0; i < n; ++i) {
    std::vector<unsigned> out;
    data.getEdges(i, out);
    for (const unsigned j : out) {
      if (j <= i) continue;  // PRM's graph is undirected: each edge once, a < b
      const double len = distance(roadmap.nodes[i], roadmap.nodes[j]);
      roadmap.edges.push_back({static_cast<int>(i), static_cast<int>(j), len});
    }
  }
  // PlannerData stores an undirected edge in one direction or both; collect the other side.
  for (unsigned i = 0; i < n; ++i) {
    std::vector<unsigned> out;
    data.getEdges(i, out);
    for (const unsigned j : out)
      if (j < i && !data.edgeExists(j, i))
        roadmap.edges.push_back({static_cast<int>(j), static_cast<int>(i),
                                 distance(roadmap.nodes[i], roadmap.nodes[j])});
  }
  std::sort(roadmap.edges.begin(), roadmap.edges.end(),
            [](const RoadmapEdge& p, const RoadmapEdge& q) {
              return p.a != q.a ? p.a < q.a : p.b < q.b;
            });
  roadmap.edges.erase(std::unique(roadmap.edges.begin(), roadmap.edges.end(),
                                  [](const RoadmapEdge& p, const RoadmapEdge& q) {
                                    return p.a == q.a && p.b == q.b;
                                  }),
                      roadmap.edges.end());
  for (const RoadmapEdge& e : roadmap.edges) {
    roadmap.adjacency[static_cast<std::size_t>(e.a)].push_back({e.b, e.length});
    roadmap.adjacency[static_cast<std::size_t>(e.b)].push_back({e.a, e.length});
  }
  return roadmap;
}

namespace {

/// The nodes `p` joins: the nearest nodes it sees, at most `limit` of the 4·limit nearest.
std::vector<std::pair<int, double>> visible_nodes(const Roadmap& roadmap, const OccupancyMap& map,
                                                  Point2 p, double clearance, int limit) {
  std::vector<std::pair<double, int>> by_distance;
  by_distance.reserve(roadmap.nodes.size());
  for (std::size_t i = 0; i < roadmap.nodes.size(); ++i)
    by_distance.push_back({distance(p, roadmap.nodes[i]), static_cast<int>(i)});
  const std::size_t tried = std::min(by_distance.size(), static_cast<std::size_t>(4 * limit));
  std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(tried),
                    by_distance.end());
  std::vector<std::pair<int, double>> seen;
  for (std::size_t k = 0; k < tried && static_cast<int>(seen.size()) < limit; ++k)
    if (clear_segment(map, p, roadmap.nodes[static_cast<std::size_t>(by_distance[k].second)],
                      clearance))
      seen.push_back({by_distance[k].second, by_distance[k].first});
  return seen;
}

std::vector<Point2> shortest_path_impl(const Roadmap& roadmap, const OccupancyMap& map,
                                       Point2 start, Point2 goal, double endpoint_clearance) {
  if (clear_segment(map, start, goal, std::max(endpoint_clearance, roadmap.options.clearance)))
    return {start, goal};
  const int k = roadmap.options.neighbours;
  const auto from_start = visible_nodes(roadmap, map, start, endpoint_clearance, k);
  const auto to_goal = visible_nodes(roadmap, map, goal, endpoint_clearance, k);
  if (from_start.empty() || to_goal.empty()) return {};
  // A* over the nodes; the goal is the virtual node n, reached from the nodes it sees.
  const int n = static_cast<int>(roadmap.nodes.size());
  std::vector<double> to_goal_cost(static_cast<std::size_t>(n),
                                   std::numeric_limits<double>::infinity());
  for (const auto& [j, d] : to_goal) to_goal_cost[static_cast<std::size_t>(j)] = d;
  std::vector<double> g(static_cast<std::size_t>(n + 1), std::numeric_limits<double>::infinity());
  std::vector<int> parent(static_cast<std::size_t>(n + 1), -1);  // -1: from start
  std::vector<char> closed(static_cast<std::size_t>(n + 1), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const auto heuristic = [&](int i) {
    return i == n ? 0.0 : distance(roadmap.nodes[static_cast<std::size_t>(i)], goal);
  };
  for (const auto& [j, d] : from_start) {
    g[static_cast<std::size_t>(j)] = d;
    open.push({d + heuristic(j), j});
  }
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    if (closed[static_cast<std::size_t>(i)]) continue;
    closed[static_cast<std::size_t>(i)] = 1;
    if (i == n) break;
    const double gi = g[static_cast<std::size_t>(i)];
    // A closed node keeps its parent: a rounding-level "improvement" could otherwise point
    // it at its own descendant and make the parent chain a cycle.
    const auto relax = [&](int j, double w) {
      if (!closed[static_cast<std::size_t>(j)] && gi + w < g[static_cast<std::size_t>(j)]) {
        g[static_cast<std::size_t>(j)] = gi + w;
        parent[static_cast<std::size_t>(j)] = i;
        open.push({gi + w + heuristic(j), j});
      }
    };
    for (const auto& [j, w] : roadmap.adjacency[static_cast<std::size_t>(i)]) relax(j, w);
    if (std::isfinite(to_goal_cost[static_cast<std::size_t>(i)]))
      relax(n, to_goal_cost[static_cast<std::size_t>(i)]);
  }
  if (!closed[static_cast<std::size_t>(n)]) return {};
  std::vector<Point2> path{goal};
  for (int i = parent[static_cast<std::size_t>(n)]; i != -1;
       i = parent[static_cast<std::size_t>(i)])
    path.push_back(roadmap.nodes[static_cast<std::size_t>(i)]);
  path.push_back(start);
  std::reverse(path.begin(), path.end());
  // A start or goal on a node joins it at distance 0: one point, not two.
  path.erase(std::unique(path.begin(), path.end(),
                         [](Point2 p, Point2 q) { return distance(p, q) < 1e-6; }),
             path.end());
  if (path.size() == 1) path.push_back(goal);  // start and goal on the same node
  return path;
}

/// The lowest clearance along the curve, sampled every 5 cm, and where it is (arc length);
/// a sample in a cell that is not free, or dangerous, counts as clearance −1.
std::pair<double, double> lowest_clearance(const ClothoidSpline& curve, const OccupancyMap& map) {
  double lowest = std::numeric_limits<double>::infinity(), where = 0.0;
  for (const CurveState& c : curve.sample(0.05)) {
    const Point2 p{c.x, c.y};
    const double cl = map.free_at(p) && !map.dangerous_at(p) ? map.clearance_at(p) : -1.0;
    if (cl < lowest) lowest = cl, where = c.s;
  }
  return {lowest, where};
}

}  // namespace

std::vector<Point2> shortest_path(const Roadmap& roadmap, const OccupancyMap& map, Point2 start,
                                  Point2 goal) {
  HARC_THROW_UNLESS(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(goal.x) &&
                        std::isfinite(goal.y),
                    start.x, start.y, goal.x, goal.y);
  return shortest_path_impl(roadmap, map, start, goal, roadmap.options.clearance);
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kStartNotFree: return "start not free";
    case PlanStatus::kGoalNotFree: return "goal not free";
    case PlanStatus::kNoPath: return "no path";
    case PlanStatus::kCurveBlocked: return "curve blocked";
  }
  return "?";
}

ReferencePlan plan_reference(const Roadmap& roadmap, const OccupancyMap& map, Point2 start,
                             Point2 goal, const PlanOptions& options) {
  HARC_THROW_UNLESS(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(goal.x) &&
                        std::isfinite(goal.y),
                    start.x, start.y, goal.x, goal.y);
  HARC_THROW_UNLESS(!options.start_heading || std::isfinite(*options.start_heading));
  HARC_THROW_UNLESS(options.curve_clearance >= 0.0 && options.max_refinements >= 0,
                    options.curve_clearance, options.max_refinements);
  ReferencePlan plan;
  // The walker itself may stand closer to a wall than the roadmap's margin: the ends only
  // need the curve's.
  if (!clear_at(map, start, options.curve_clearance)) {
    plan.status = PlanStatus::kStartNotFree;
    return plan;
  }
  if (!clear_at(map, goal, options.curve_clearance)) {
    plan.status = PlanStatus::kGoalNotFree;
    return plan;
  }
  plan.roadmap_path = shortest_path_impl(roadmap, map, start, goal, options.curve_clearance);
  // Start and goal closer than the curve's sampling admit no curve worth following.
  if (plan.roadmap_path.size() < 2 || distance(start, goal) < 0.05) {
    plan.status = PlanStatus::kNoPath;
    return plan;
  }
  const std::vector<Point2>& path = plan.roadmap_path;
  const std::size_t last = path.size() - 1;
  // Shortcut: from each kept point, jump to the farthest point the straight line reaches.
  std::vector<std::size_t> kept{0};
  while (kept.back() != last) {
    std::size_t j = last;
    while (j > kept.back() + 1 &&
           !clear_segment(map, path[kept.back()], path[j], roadmap.options.clearance))
      --j;
    kept.push_back(j);
  }
  SplineEnds ends;
  ends.start_heading = options.start_heading;
  for (int refinement = 0;; ++refinement) {
    plan.waypoints.clear();
    for (const std::size_t i : kept) plan.waypoints.push_back(path[i]);
    G2Fit fit = fit_g2_spline(plan.waypoints, ends);
    const auto [lowest, where] = lowest_clearance(fit.spline, map);
    if (lowest >= options.curve_clearance) {
      plan.min_clearance = lowest;
      plan.curve.emplace(std::move(fit.spline));
      plan.status = PlanStatus::kOk;
      return plan;
    }
    // The span whose clothoid comes too close gets back the middle of its dropped points.
    std::size_t span = 0;
    double s0 = 0.0;
    const auto& segments = fit.spline.segments();
    while (span + 1 < segments.size() && s0 + segments[span].length() < where)
      s0 += segments[span++].length();
    if (refinement >= options.max_refinements || kept[span + 1] - kept[span] < 2) {
      plan.status = PlanStatus::kCurveBlocked;
      plan.min_clearance = lowest;
      return plan;
    }
    kept.insert(kept.begin() + static_cast<std::ptrdiff_t>(span) + 1,
                (kept[span] + kept[span + 1]) / 2);
  }
}

ReferencePlan plan_reference(const Roadmap& roadmap, const OccupancyMap& map, const Pose2& start,
                             Point2 goal, PlanOptions options) {
  options.start_heading = start.theta;
  return plan_reference(roadmap, map, Point2{start.x, start.y}, goal, options);
}

}  // namespace harc::walker_arbitration
