#include "harc/walker_arbitration/obstacle_detour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "harc/base/check.hpp"
#include "harc/base/error.hpp"

namespace harc::walker_arbitration {

void check_detour_config(const DetourConfig& c) {
  HARC_THROW_UNLESS(c.margin > 0 && c.min_clearance >= 0 && c.min_map_clearance >= 0 &&
                        c.lookahead > 0 && c.approach > 0 && c.rejoin > 0 && c.check_step > 0 &&
                        c.lookahead / c.check_step <= 1e5,
                    c.margin, c.min_clearance, c.min_map_clearance, c.lookahead, c.approach,
                    c.rejoin, c.check_step);
}

void check_obstacles(const std::vector<Circle>& obstacles) {
  HARC_THROW_UNLESS(obstacles.size() <= kMaxObstacles, obstacles.size(), kMaxObstacles);
  for (const Circle& o : obstacles)
    HARC_THROW_UNLESS(std::isfinite(o.center.x) && std::isfinite(o.center.y) &&
                          std::isfinite(o.radius) && o.radius >= 0,
                      o.center.x, o.center.y, o.radius);
}

namespace {

/// The smallest distance from p to an obstacle's edge (negative inside one).
double edge_distance(Point2 p, const std::vector<Circle>& obstacles) {
  double best = std::numeric_limits<double>::infinity();
  for (const Circle& o : obstacles)
    best = std::min(best, std::hypot(p.x - o.center.x, p.y - o.center.y) - o.radius);
  return best;
}

bool blocked_at(const ClothoidSpline& curve, double s, const std::vector<Circle>& obstacles,
                double min_clearance) {
  const CurveState c = curve.at(s);
  return edge_distance({c.x, c.y}, obstacles) < min_clearance;
}

/// Every check_step of `path` clear of the obstacles and, with a map, on free, safe cells.
bool path_valid(const ClothoidSpline& path, const std::vector<Circle>& obstacles,
                const OccupancyMap* map, const SemanticPriors* priors, const DetourConfig& config) {
  for (const CurveState& c : path.sample(config.check_step)) {
    const Point2 p{c.x, c.y};
    if (edge_distance(p, obstacles) < config.min_clearance) return false;
    if (priors != nullptr && priors->stairs_at(p)) return false;
    if (map != nullptr && (!map->free_at(p) || map->clearance_at(p) < config.min_map_clearance ||
                           map->dangerous_at(p)))
      return false;
  }
  return true;
}

}  // namespace

std::vector<Clothoid> spline_tail(const ClothoidSpline& curve, double s, double heading) {
  HARC_THROW_UNLESS(s >= 0.0 && s < curve.length(), s, curve.length());
  const CurveState at = curve.at(s);
  const double shift = 2.0 * M_PI * std::round((heading - at.theta) / (2.0 * M_PI));
  std::vector<Clothoid> out;
  double offset = 0.0;
  for (const Clothoid& seg : curve.segments()) {
    const double begin = offset, end = offset + seg.length();
    offset = end;
    if (end <= s) continue;
    if (begin < s) {
      const CurveState c = seg.at(s - begin);
      out.emplace_back(Pose2{c.x, c.y, c.theta + shift}, c.kappa, seg.dkappa(), end - s);
    } else {
      const Pose2& p = seg.start();
      out.emplace_back(Pose2{p.x, p.y, p.theta + shift}, seg.kappa(), seg.dkappa(), seg.length());
    }
  }
  return out;
}

std::optional<std::pair<double, double>> blocked_stretch(const ClothoidSpline& reference,
                                                         double s_now,
                                                         const std::vector<Circle>& obstacles,
                                                         const DetourConfig& config) {
  check_obstacles(obstacles);
  check_detour_config(config);
  if (obstacles.empty()) return std::nullopt;
  const double length = reference.length();
  const double start = std::clamp(s_now, 0.0, length);
  const double end = std::min(length, start + config.lookahead);
  const double gap = config.approach + config.rejoin;
  std::optional<std::pair<double, double>> run;
  double last_blocked = -std::numeric_limits<double>::infinity();
  // Scan on past the lookahead while a run is open, so a stretch is never cut in two.
  for (double s = start; s <= length; s += config.check_step) {
    const bool blocked = blocked_at(reference, s, obstacles, config.min_clearance);
    if (blocked) {
      if (!run) run = std::make_pair(s, s);
      run->second = s;
      last_blocked = s;
    } else if (run && s - last_blocked > gap) {
      break;
    } else if (!run && s > end) {
      break;
    }
  }
  if (run && blocked_at(reference, length, obstacles, config.min_clearance)) run->second = length;
  return run;
}

Detour plan_detour(const ClothoidSpline& reference, const Pose2& pose, double s_now,
                   const std::vector<Circle>& obstacles, const OccupancyMap* map,
                   const DetourConfig& config, const SemanticPriors* priors) {
  HARC_THROW_UNLESS(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta),
                    pose.x, pose.y, pose.theta);
  Detour out;
  const auto stretch = blocked_stretch(reference, s_now, obstacles, config);
  if (!stretch) return out;
  out.blocked_from = stretch->first;
  out.blocked_to = stretch->second;
  const double length = reference.length();
  if (stretch->second >= length - 1e-9) {  // the goal itself is blocked: nothing re-joins
    out.status = DetourStatus::kBlocked;
    return out;
  }
  // The obstacles of the stretch, by their closest point on the reference.
  struct Passed {
    double s;
    CurveState c;
    Circle o;
  };
  std::vector<Passed> passed;
  const double lo = std::max(0.0, stretch->first - config.approach);
  const double hi = std::min(length, stretch->second + config.rejoin);
  for (const Circle& o : obstacles) {
    double best_s = lo, best_d = std::numeric_limits<double>::infinity();
    for (double s = lo; s <= hi; s += config.check_step) {
      const CurveState c = reference.at(s);
      const double d = std::hypot(c.x - o.center.x, c.y - o.center.y);
      if (d < best_d) {
        best_d = d;
        best_s = s;
      }
    }
    if (best_d - o.radius < config.min_clearance)
      passed.push_back({best_s, reference.at(best_s), o});
  }
  std::sort(passed.begin(), passed.end(),
            [](const Passed& a, const Passed& b) { return a.s < b.s; });
  // The side away from the first obstacle's centre first: the shorter way round as a rule.
  const CurveState& first = passed.front().c;
  const double first_lateral = -(passed.front().o.center.x - first.x) * std::sin(first.theta) +
                               (passed.front().o.center.y - first.y) * std::cos(first.theta);
  const int preferred = first_lateral > 0 ? -1 : 1;

  const double s_rejoin = std::min(length, stretch->second + config.rejoin);
  const CurveState rejoin = reference.at(s_rejoin);
  const double s_leave = stretch->first - config.approach;
  for (const double scale : {1.0, 1.5, 2.0}) {
    std::optional<ClothoidSpline> best;
    int best_side = 0;
    for (const int side : {preferred, -preferred}) {
      std::vector<Point2> points{{pose.x, pose.y}};
      if (s_leave > s_now + 0.5 * config.approach) {
        const CurveState c = reference.at(s_leave);
        points.push_back({c.x, c.y});
      }
      for (const Passed& p : passed) {
        const double offset = side * (p.o.radius + scale * config.margin);
        points.push_back({p.o.center.x - offset * std::sin(p.c.theta),
                          p.o.center.y + offset * std::cos(p.c.theta)});
      }
      points.push_back({rejoin.x, rejoin.y});
      bool distinct = true;
      for (std::size_t i = 1; i < points.size(); ++i)
        distinct = distinct &&
                   std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y) > 1e-3;
      if (!distinct) continue;
      try {
        const G2Fit fit = fit_g2_spline(points, {pose.theta, rejoin.theta});
        // Only the new part is checked: the rest of the reference was planned with the map,
        // and an obstacle further on is the next detour's.
        if (!path_valid(fit.spline, obstacles, map, priors, config)) continue;
        std::vector<Clothoid> segments = fit.spline.segments();
        if (s_rejoin < length) {
          for (Clothoid& c : spline_tail(reference, s_rejoin, segments.back().theta_end()))
            segments.push_back(std::move(c));
        }
        ClothoidSpline candidate(std::move(segments));
        if (!best || candidate.length() < best->length()) {
          best = std::move(candidate);
          best_side = side;
        }
      } catch (const harc::Error&) {
        continue;  // a waypoint list no clothoid joins (doubling back): try the next candidate
      }
    }
    if (best) {
      out.status = DetourStatus::kDetour;
      out.path = std::move(best);
      out.side = best_side;
      out.rejoin_s = s_rejoin;
      return out;
    }
  }
  out.status = DetourStatus::kBlocked;
  return out;
}

}  // namespace harc::walker_arbitration
