#include "harc/walker_can_sim/user_route.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace harc::walker_can_sim {

using walker_arbitration::CellIndex;
using walker_arbitration::OccupancyMap;
using walker_arbitration::Point2;

const char* to_string(RouteStatus status) {
  switch (status) {
    case RouteStatus::kFound: return "found";
    case RouteStatus::kStartBlocked: return "start blocked";
    case RouteStatus::kGoalBlocked: return "goal blocked";
    case RouteStatus::kNoPath: return "no path";
  }
  return "?";
}

namespace {

bool walkable(const OccupancyMap& map, CellIndex c, const GridPlannerParams& p) {
  return map.contains(c) && map.is_free(c) && !map.is_dangerous(c) &&
         map.clearance(c) >= p.hard_clearance_m;
}

double cost_factor(double clearance, const GridPlannerParams& p) {
  const double span = std::max(1e-6, p.preferred_clearance_m - p.hard_clearance_m);
  return 1.0 + p.wall_aversion * std::max(0.0, p.preferred_clearance_m - clearance) / span;
}

double distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

std::vector<Point2> resample(const std::vector<Point2>& in, double spacing) {
  std::vector<Point2> out{in.front()};
  double carried = 0.0;  // arc length since the last sample
  for (std::size_t i = 1; i < in.size(); ++i) {
    const double len = distance(in[i - 1], in[i]);
    double at = spacing - carried;
    while (at <= len) {
      const double t = at / len;
      out.push_back(
          {in[i - 1].x + t * (in[i].x - in[i - 1].x), in[i - 1].y + t * (in[i].y - in[i - 1].y)});
      at += spacing;
    }
    carried = len - (at - spacing);
  }
  if (distance(out.back(), in.back()) > 1e-9) out.push_back(in.back());
  return out;
}

/// Moving average of Eq. U2 with a window that shrinks symmetrically at the ends (so the
/// ends stay put); a smoothed point that would come closer than c_hard to a wall is pulled
/// back towards its original by bisection.
/// Whether a walker whose rear axle is at q, heading along (dx, dy), keeps c_hard at its rear
/// axle and at its front (front_reach ahead): a person minds the front of what they push.
bool clear_enough(const OccupancyMap& map, Point2 q, double dx, double dy, double front_reach,
                  const GridPlannerParams& p) {
  const double norm = std::hypot(dx, dy);
  if (map.clearance_at(q) < p.hard_clearance_m) return false;
  if (norm < 1e-9) return true;
  const Point2 front{q.x + front_reach * dx / norm, q.y + front_reach * dy / norm};
  return map.clearance_at(front) >= p.hard_clearance_m;
}

std::vector<Point2> smooth(const OccupancyMap& map, const std::vector<Point2>& in, int half,
                           double front_reach, const GridPlannerParams& p) {
  const int n = static_cast<int>(in.size());
  std::vector<Point2> out(in);
  for (int i = 1; i + 1 < n; ++i) {
    const int k = std::min({half, i, n - 1 - i});
    Point2 sum;
    for (int j = i - k; j <= i + k; ++j) {
      sum.x += in[j].x;
      sum.y += in[j].y;
    }
    Point2 q{sum.x / (2 * k + 1), sum.y / (2 * k + 1)};
    const double dx = in[i + 1].x - in[i - 1].x, dy = in[i + 1].y - in[i - 1].y;
    const auto ok = [&](Point2 r) { return clear_enough(map, r, dx, dy, front_reach, p); };
    for (int it = 0; it < 6 && !ok(q); ++it) q = {0.5 * (q.x + in[i].x), 0.5 * (q.y + in[i].y)};
    if (ok(q)) out[i] = q;
  }
  return out;
}

}  // namespace

GridRoute plan_grid_route(const OccupancyMap& map, Point2 start, Point2 goal,
                          const GridPlannerParams& params) {
  GridRoute route;
  const auto s = map.cell_at(start);
  const auto g = map.cell_at(goal);
  if (!s || !map.is_free(*s)) {
    route.status = RouteStatus::kStartBlocked;
    return route;
  }
  if (!g || !map.is_free(*g) || map.is_dangerous(*g)) {
    route.status = RouteStatus::kGoalBlocked;
    return route;
  }
  const int w = map.width();
  const auto id = [w](CellIndex c) { return static_cast<std::size_t>(c.y) * w + c.x; };
  const std::size_t cells = static_cast<std::size_t>(w) * map.height();
  std::vector<float> cost(cells, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> parent(cells, -1);
  std::vector<bool> closed(cells, false);
  const double res = map.resolution();
  const auto heuristic = [&](CellIndex c) { return res * std::hypot(c.x - g->x, c.y - g->y); };
  using Entry = std::pair<double, std::int32_t>;  // (cost + heuristic, cell)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[id(*s)] = 0.0F;
  open.emplace(heuristic(*s), static_cast<std::int32_t>(id(*s)));
  const auto passable = [&](CellIndex c) {
    return (c.x == g->x && c.y == g->y) || walkable(map, c, params);
  };
  while (!open.empty()) {
    const auto [f, at] = open.top();
    open.pop();
    if (closed[at]) continue;
    closed[at] = true;
    const CellIndex c{at % w, at / w};
    if (c.x == g->x && c.y == g->y) break;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const CellIndex n{c.x + dx, c.y + dy};
        if (!passable(n)) continue;
        if (dx != 0 && dy != 0 && (!passable({c.x + dx, c.y}) || !passable({c.x, c.y + dy})))
          continue;  // no diagonal past a blocked corner
        const double step = res * (dx != 0 && dy != 0 ? M_SQRT2 : 1.0);
        const double next = cost[at] + step * cost_factor(map.clearance(n), params);
        if (next < cost[id(n)]) {
          cost[id(n)] = static_cast<float>(next);
          parent[id(n)] = at;
          open.emplace(next + heuristic(n), static_cast<std::int32_t>(id(n)));
        }
      }
    }
  }
  if (!closed[id(*g)]) return route;  // kNoPath
  for (std::int32_t at = static_cast<std::int32_t>(id(*g)); at >= 0; at = parent[at]) {
    route.cells.push_back({at % w, at / w});
  }
  std::reverse(route.cells.begin(), route.cells.end());
  route.cost = cost[id(*g)];
  route.status = RouteStatus::kFound;
  return route;
}

ShapedRoute shape_route(const OccupancyMap& map, const GridRoute& route, Point2 start, Point2 goal,
                        const GridPlannerParams& planner, const RouteShapeParams& shape,
                        std::mt19937_64& rng) {
  HARC_THROW_UNLESS(route.status == RouteStatus::kFound && !route.cells.empty(),
                    to_string(route.status));
  HARC_THROW_UNLESS(shape.spacing_m > 0.0 && shape.smoothing_m >= 0.0, shape.spacing_m,
                    shape.smoothing_m);
  std::vector<Point2> raw;
  raw.reserve(route.cells.size() + 2);
  raw.push_back(start);
  for (std::size_t i = 1; i + 1 < route.cells.size(); ++i)
    raw.push_back(map.center(route.cells[i]));
  raw.push_back(goal);
  if (distance(start, goal) < 1e-9) return {{start}, {start}};
  std::vector<Point2> pts = resample(raw, shape.spacing_m);
  const int half = static_cast<int>(std::lround(0.5 * shape.smoothing_m / shape.spacing_m));
  pts = smooth(map, pts, half, shape.front_reach_m, planner);

  // The lane offset of Eq. U3: a side and size of one's own, drifting along the way.
  std::uniform_real_distribution<double> magnitude(shape.offset_min_m, shape.offset_max_m);
  std::bernoulli_distribution left(0.5);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double o0 = (left(rng) ? 1.0 : -1.0) * magnitude(rng);
  const double decay = std::exp(-shape.spacing_m / std::max(1e-6, shape.drift_length_m));
  const double kick = shape.drift_sigma_m * std::sqrt(1.0 - decay * decay);
  double u = shape.drift_sigma_m * unit(rng);
  double total = 0.0;
  std::vector<double> arc(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) arc[i] = total += distance(pts[i - 1], pts[i]);
  std::vector<Point2> shifted(pts);
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    u = decay * u + kick * unit(rng);
    const double fade = std::clamp(std::min(arc[i], total - arc[i]) / shape.fade_m, 0.0, 1.0);
    const double tx = pts[i + 1].x - pts[i - 1].x, ty = pts[i + 1].y - pts[i - 1].y;
    const double norm = std::hypot(tx, ty);
    if (norm < 1e-9) continue;
    const Point2 normal{-ty / norm, tx / norm};
    for (double o = fade * (o0 + u); std::fabs(o) > 1e-3; o *= 0.7) {
      const Point2 q{pts[i].x + o * normal.x, pts[i].y + o * normal.y};
      if (clear_enough(map, q, tx, ty, shape.front_reach_m, planner)) {
        shifted[i] = q;
        break;
      }
    }
  }
  return {smooth(map, shifted, half, shape.front_reach_m, planner), std::move(pts)};
}

}  // namespace harc::walker_can_sim
