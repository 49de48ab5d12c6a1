#include "harc/semantic_prior/crowd_sim.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>

#include "grid_planner.hpp"

namespace harc::semantic_prior {
namespace {

using C = SemanticClass;
constexpr float kX = detail::kClosed;

/// Cost per metre of each class (index order of classes.hpp) for each route profile.
enum Profile { kWalker, kShortcutWalker, kBikerProfile, kSkaterProfile, kProfiles };
// clang-format off
constexpr std::array<std::array<float, kNumClasses>, kProfiles> kCost = {{
  //  ped  road  bike grass tree bldg  ent  obst park  sit stairs shade inter
  {{1.0F, kX,  2.5F, 5.0F, 4.0F, kX, 1.0F, kX, 2.0F, 1.5F, 1.3F, 1.0F, 1.0F}},  // walker
  {{1.0F, kX,  2.0F, 1.4F, 1.6F, kX, 1.0F, kX, 1.6F, 1.5F, 1.3F, 1.0F, 1.0F}},  // cuts grass
  {{1.8F, 1.5F, 1.0F, 6.0F, 6.0F, kX, 1.2F, kX, 2.0F, kX,  kX,  1.8F, 1.0F}},   // biker
  {{1.0F, kX,  1.2F, 12.F, 10.F, kX, 1.0F, kX, 2.0F, 3.0F, kX,  1.0F, 1.0F}},   // skater
}};
/// Speed factor of the class underfoot, by agent type.
constexpr std::array<std::array<double, kNumClasses>, 3> kSpeedFactor = {{
  {{1.0, 1.0, 1.0, 0.85, 0.85, 1.0, 0.6, 1.0, 0.9, 0.6, 0.5, 1.0, 1.1}},  // pedestrian
  {{0.6, 1.0, 1.0, 0.5,  0.5,  1.0, 0.3, 1.0, 0.6, 0.5, 0.3, 0.6, 0.7}},  // biker
  {{0.9, 1.0, 1.0, 0.5,  0.5,  1.0, 0.4, 1.0, 0.7, 0.5, 0.3, 0.9, 0.9}},  // skater
}};
// clang-format on

struct Stop {
  double s = 0.0;         ///< arc length, m
  double duration = 0.0;  ///< s
};

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

class Simulator {
 public:
  Simulator(const CampusScene& scene, const CrowdConfig& config, Rng& rng)
      : scene_(scene), map_(scene.map), config_(config), rng_(rng) {
    for (int p = 0; p < kProfiles; ++p) {
      cost_[static_cast<std::size_t>(p)].resize(map_.cells.size());
      for (std::size_t i = 0; i < map_.cells.size(); ++i) {
        cost_[static_cast<std::size_t>(p)][i] = kCost[static_cast<std::size_t>(p)][map_.cells[i]];
      }
    }
    result_.scale = {config.video_metres_per_pixel, config.fps};
  }

  CrowdResult run() {
    const double dt_arrival = 60.0 / config_.agents_per_minute;
    double t = rng_.uniform(0.0, dt_arrival);
    int id = 0;
    while (t < config_.duration_s) {
      agent(id++, t);
      t += -std::log(1.0 - rng_.uniform()) * dt_arrival;  // Poisson arrivals
    }
    result_.agents = static_cast<std::size_t>(id);
    return std::move(result_);
  }

 private:
  std::uint8_t cls(double x, double y) const {
    const int c = std::clamp(static_cast<int>(x / map_.resolution), 0, map_.width - 1);
    const int r = std::clamp(static_cast<int>(y / map_.resolution), 0, map_.height - 1);
    return map_.at(r, c);
  }

  /// Bikers and skaters come and go by the border and the entrances (bike racks); nobody
  /// starts or ends on a cell their profile cannot enter.
  bool usable_by(const Place& p, AgentType type, int profile) const {
    const std::size_t cell = static_cast<std::size_t>(p.row) * map_.width + p.col;
    if (!std::isfinite(cost_[static_cast<std::size_t>(profile)][cell])) return false;
    if (type == AgentType::kPedestrian) return true;
    return p.kind == PlaceKind::kBorder || p.kind == PlaceKind::kEntrance;
  }

  /// A place index by popularity among those `type` uses, not `exclude`; -1 if none.
  int pick_place(AgentType type, int profile, int exclude, bool no_sitting) {
    double total = 0.0;
    for (std::size_t i = 0; i < scene_.places.size(); ++i) {
      const Place& p = scene_.places[i];
      if (static_cast<int>(i) == exclude || !usable_by(p, type, profile)) continue;
      if (no_sitting && p.kind == PlaceKind::kSitting) continue;
      total += p.popularity;
    }
    if (total <= 0.0) return -1;
    double u = rng_.uniform(0.0, total);
    for (std::size_t i = 0; i < scene_.places.size(); ++i) {
      const Place& p = scene_.places[i];
      if (static_cast<int>(i) == exclude || !usable_by(p, type, profile)) continue;
      if (no_sitting && p.kind == PlaceKind::kSitting) continue;
      u -= p.popularity;
      if (u <= 0.0) return static_cast<int>(i);
    }
    return -1;
  }

  const detail::RouteField& field(int profile, int place) {
    auto& slot = fields_[{profile, place}];
    if (!slot) {
      const Place& p = scene_.places[static_cast<std::size_t>(place)];
      slot = std::make_unique<detail::RouteField>(cost_[static_cast<std::size_t>(profile)],
                                                  map_.height, map_.width, map_.resolution, p.row,
                                                  p.col);
    }
    return *slot;
  }

  /// The route as smoothed points in metres, with the agent's lateral offset.
  std::vector<Point2> route(int profile, int from, int to, double offset) {
    const Place& a = scene_.places[static_cast<std::size_t>(from)];
    const auto cells = field(profile, to).route_from(a.row, a.col);
    std::vector<Point2> pts;
    for (const auto& [r, c] : cells)
      pts.push_back({(c + 0.5) * map_.resolution, (r + 0.5) * map_.resolution});
    if (pts.size() < 2) return pts;
    // Moving average over 5 cells takes the grid's staircase out; the ends stay.
    std::vector<Point2> smooth = pts;
    for (std::size_t i = 2; i + 2 < pts.size(); ++i) {
      double x = 0.0, y = 0.0;
      for (std::size_t k = i - 2; k <= i + 2; ++k) {
        x += pts[k].x;
        y += pts[k].y;
      }
      smooth[i] = {x / 5.0, y / 5.0};
    }
    // Lateral offset, shrunk where it would leave the cells the route is allowed on.
    const auto& cost = cost_[static_cast<std::size_t>(profile)];
    for (std::size_t i = 1; i + 1 < smooth.size(); ++i) {
      const double dx = smooth[i + 1].x - smooth[i - 1].x;
      const double dy = smooth[i + 1].y - smooth[i - 1].y;
      const double len = std::hypot(dx, dy);
      if (len <= 1e-9) continue;
      const double nx = -dy / len, ny = dx / len;
      const double ramp = std::min({1.0, i / 6.0, (smooth.size() - 1 - i) / 6.0});
      for (double o = offset * ramp; std::fabs(o) > 0.02; o *= 0.5) {
        const Point2 q{smooth[i].x + o * nx, smooth[i].y + o * ny};
        const int qc = static_cast<int>(q.x / map_.resolution),
                  qr = static_cast<int>(q.y / map_.resolution);
        if (qr < 0 || qc < 0 || qr >= map_.height || qc >= map_.width) continue;
        const std::uint8_t here = map_.cells[static_cast<std::size_t>(qr) * map_.width + qc];
        if (cost[static_cast<std::size_t>(qr) * map_.width + qc] <=
                kCost[static_cast<std::size_t>(profile)][cls(smooth[i].x, smooth[i].y)] + 0.01F &&
            here != idx_entrance()) {
          smooth[i] = q;
          break;
        }
      }
    }
    return smooth;
  }
  static std::uint8_t idx_entrance() { return static_cast<std::uint8_t>(C::kEntrance); }

  void emit(int id, AgentType type, double t, Point2 p, bool lost) {
    const double noise = config_.position_noise_m;
    const double x = p.x + rng_.normal(0.0, noise);
    const double y = p.y + rng_.normal(0.0, noise);
    const double half = (type == AgentType::kPedestrian ? 0.35 : 0.8);
    const double px = config_.video_metres_per_pixel;
    SddRow r;
    r.track_id = id;
    r.xmin = (x - half) / px;
    r.xmax = (x + half) / px;
    r.ymin = (y - half) / px;
    r.ymax = (y + half) / px;
    r.frame = static_cast<int>(std::lround(t * config_.fps));
    r.lost = lost;
    const bool hidden = cls(p.x, p.y) == static_cast<std::uint8_t>(C::kTreeFoliage);
    r.occluded = hidden;
    r.generated = hidden;
    r.label = sdd_label(type);
    result_.rows.push_back(std::move(r));
  }

  void agent(int id, double t0) {
    const double u = rng_.uniform();
    const AgentType type = u < config_.biker_share ? AgentType::kBiker
                           : u < config_.biker_share + config_.skater_share
                               ? AgentType::kSkater
                               : AgentType::kPedestrian;
    const int profile = type == AgentType::kBiker             ? kBikerProfile
                        : type == AgentType::kSkater          ? kSkaterProfile
                        : rng_.chance(config_.shortcut_share) ? kShortcutWalker
                                                              : kWalker;
    const double v_des = type == AgentType::kBiker ? std::clamp(rng_.normal(4.2, 0.9), 2.0, 6.5)
                         : type == AgentType::kSkater
                             ? std::clamp(rng_.normal(2.8, 0.5), 1.5, 4.5)
                             : std::clamp(rng_.normal(1.35, 0.25), 0.6, 2.0);
    const double offset = rng_.normal(0.0, type == AgentType::kPedestrian ? 0.45 : 0.3);

    int from = pick_place(type, profile, -1, false);
    if (from < 0) {
      ++result_.unroutable;
      return;
    }
    const double step = config_.frame_stride / config_.fps;
    double t = std::round(t0 / step) * step;
    bool first_leg = true;
    for (int leg = 0; leg < 3; ++leg) {  // a bench visit continues once or twice
      int to = -1;
      std::vector<Point2> path;
      for (int tries = 0; tries < 8 && path.size() < 2; ++tries) {
        to = pick_place(type, profile, from, !first_leg);
        if (to < 0) break;
        path = route(profile, from, to, offset);
      }
      if (path.size() < 2) {
        if (first_leg) ++result_.unroutable;
        return;
      }
      const Place& origin = scene_.places[static_cast<std::size_t>(from)];
      const Place& dest = scene_.places[static_cast<std::size_t>(to)];
      // Arc lengths and stops.
      std::vector<double> s(path.size(), 0.0);
      for (std::size_t i = 1; i < path.size(); ++i) {
        s[i] = s[i - 1] + std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
      }
      std::vector<Stop> stops;
      if (first_leg) {
        if (origin.kind == PlaceKind::kEntrance) stops.push_back({0.0, rng_.uniform(0.5, 2.0)});
        if (origin.kind == PlaceKind::kParking) stops.push_back({0.0, rng_.uniform(2.0, 6.0)});
      }
      const double p_wait = type == AgentType::kPedestrian ? 0.5
                            : type == AgentType::kSkater   ? 0.4
                                                           : 0.3;
      const auto zone = static_cast<std::uint8_t>(C::kIntersectionZone);
      for (std::size_t i = 3; i < path.size(); ++i) {
        if (cls(path[i].x, path[i].y) == zone && cls(path[i - 1].x, path[i - 1].y) != zone &&
            rng_.chance(p_wait)) {
          stops.push_back({s[i - 2], rng_.uniform(1.5, 8.0)});
        }
      }
      if (rng_.chance(0.12))
        stops.push_back({rng_.uniform(0.0, s.back()), rng_.uniform(3.0, 15.0)});
      double end_dwell = 0.0;
      switch (dest.kind) {
        case PlaceKind::kEntrance: end_dwell = rng_.uniform(1.0, 4.0); break;
        case PlaceKind::kSitting: end_dwell = rng_.uniform(30.0, 240.0); break;
        case PlaceKind::kParking: end_dwell = rng_.uniform(3.0, 10.0); break;
        case PlaceKind::kBorder: end_dwell = 0.0; break;
      }
      if (end_dwell > 0.0) stops.push_back({s.back(), end_dwell});
      std::sort(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.s < b.s; });

      // Walk the path: speed by class, slowing before a stop and starting up after one.
      double pos = 0.0;
      std::size_t seg = 0;
      std::size_t next_stop = 0;
      double since_stop = 0.0;
      auto point_at = [&](double arc) {
        while (seg + 1 < s.size() && s[seg + 1] < arc) ++seg;
        const double len = s[seg + 1] - s[seg];
        const double a = len > 1e-9 ? (arc - s[seg]) / len : 0.0;
        return Point2{path[seg].x + a * (path[seg + 1].x - path[seg].x),
                      path[seg].y + a * (path[seg + 1].y - path[seg].y)};
      };
      const double end_time = config_.duration_s + 120.0;
      while (t < end_time) {
        const Point2 here = point_at(pos);
        if (next_stop < stops.size() && pos >= stops[next_stop].s - 1e-6) {
          // Stand still for the stop's length (a sample each step).
          const double until = t + stops[next_stop].duration;
          const Point2 at = point_at(std::min(stops[next_stop].s, s.back()));
          while (t < until && t < end_time) {
            emit(id, type, t, at, false);
            t += step;
          }
          ++next_stop;
          since_stop = 0.0;
          continue;
        }
        if (pos >= s.back()) break;
        emit(id, type, t, here, false);
        double v = v_des * kSpeedFactor[static_cast<std::size_t>(type)][cls(here.x, here.y)];
        if (next_stop < stops.size()) {
          const double d = stops[next_stop].s - pos;
          if (d < 2.5) v *= std::max(0.25, d / 2.5);
        }
        v *= std::min(1.0, 0.4 + since_stop / 2.0);
        const double advance = v * step;
        since_stop += advance;
        pos = std::min(s.back(), pos + advance);
        if (next_stop < stops.size()) pos = std::min(pos, stops[next_stop].s);
        t += step;
      }
      from = to;
      first_leg = false;
      if (dest.kind != PlaceKind::kSitting || !rng_.chance(0.8)) {
        // The track ends: the agent went in, drove off or left the view.
        const Point2 last = path.back();
        emit(id, type, t, last, true);
        emit(id, type, t + step, last, true);
        return;
      }
    }
  }

  const CampusScene& scene_;
  const SemanticMap& map_;
  const CrowdConfig& config_;
  Rng& rng_;
  std::array<std::vector<float>, kProfiles> cost_;
  std::map<std::pair<int, int>, std::unique_ptr<detail::RouteField>> fields_;
  CrowdResult result_;
};

}  // namespace

const char* sdd_label(AgentType type) {
  switch (type) {
    case AgentType::kPedestrian: return "Pedestrian";
    case AgentType::kBiker: return "Biker";
    case AgentType::kSkater: return "Skater";
  }
  return "Pedestrian";
}

CrowdResult simulate_crowd(const CampusScene& scene, const CrowdConfig& config, Rng& rng) {
  validate(scene.map);
  HARC_THROW_UNLESS(!scene.places.empty(), scene.places.size());
  HARC_THROW_UNLESS(config.duration_s > 0.0 && config.duration_s <= 86400.0, config.duration_s);
  HARC_THROW_UNLESS(config.agents_per_minute > 0.0 && config.agents_per_minute <= 600.0,
                    config.agents_per_minute);
  HARC_THROW_UNLESS(config.biker_share >= 0.0 && config.skater_share >= 0.0 &&
                        config.biker_share + config.skater_share <= 1.0,
                    config.biker_share, config.skater_share);
  HARC_THROW_UNLESS(config.shortcut_share >= 0.0 && config.shortcut_share <= 1.0,
                    config.shortcut_share);
  HARC_THROW_UNLESS(config.fps > 0.0 && config.fps <= 240.0, config.fps);
  HARC_THROW_UNLESS(config.frame_stride >= 1 && config.frame_stride <= 300, config.frame_stride);
  HARC_THROW_UNLESS(config.video_metres_per_pixel > 0.0, config.video_metres_per_pixel);
  HARC_THROW_UNLESS(config.position_noise_m >= 0.0 && config.position_noise_m < 1.0,
                    config.position_noise_m);
  for (const Place& p : scene.places) {
    HARC_THROW_UNLESS(
        p.row >= 0 && p.col >= 0 && p.row < scene.map.height && p.col < scene.map.width, p.row,
        p.col);
  }
  return Simulator(scene, config, rng).run();
}

}  // namespace harc::semantic_prior
