#include "harc/semantic_prior/campus.hpp"

#include <harc/base/check.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace harc::semantic_prior {
namespace {

using C = SemanticClass;
constexpr std::uint8_t idx(C c) { return static_cast<std::uint8_t>(c); }

struct Road {
  cv::Point a, b;
  int width = 7;     ///< road, cells
  int bike = 0;      ///< bike lane width each side, cells (0 = none)
  int sidewalk = 3;  ///< sidewalk width each side, cells
  int crossings = 2;
};

/// The painting state of one scene: the class image, the roads still to paint, the places.
class Canvas {
 public:
  Canvas(int size, Rng& random)
      : m(size, size, CV_8U, cv::Scalar(idx(C::kGrass))), s(size), rng(random) {}

  /// A length in the 256-cell design frame, scaled to the map.
  int u(double v) const { return static_cast<int>(std::lround(v * s / 256.0)); }
  cv::Point p(double x, double y) const { return {u(x), u(y)}; }
  int r(double lo, double hi) { return u(rng.uniform(lo, hi)); }

  bool inside(int row, int col) const { return row >= 0 && col >= 0 && row < s && col < s; }
  std::uint8_t at(int row, int col) const { return m.at<std::uint8_t>(row, col); }

  void rect(cv::Point a, cv::Point b, C c) {
    cv::rectangle(m, cv::Rect(a, b), cv::Scalar(idx(c)), cv::FILLED);
  }
  void line(cv::Point a, cv::Point b, int width, C c) {
    cv::line(m, a, b, cv::Scalar(idx(c)), std::max(1, width), cv::LINE_8);
  }
  void circle(cv::Point centre, int radius, C c) {
    cv::circle(m, centre, std::max(1, radius), cv::Scalar(idx(c)), cv::FILLED, cv::LINE_8);
  }
  /// Paints `c` on the cells of `shape` (drawn by `draw` into a scratch mask) whose class is
  /// in `over`.
  void paint_over(const std::function<void(cv::Mat&)>& draw, std::initializer_list<C> over, C c) {
    cv::Mat shape = cv::Mat::zeros(m.size(), CV_8U);
    draw(shape);
    for (int y = 0; y < s; ++y) {
      for (int x = 0; x < s; ++x) {
        if (shape.at<std::uint8_t>(y, x) == 0) continue;
        const std::uint8_t here = at(y, x);
        for (C o : over) {
          if (here == idx(o)) {
            m.at<std::uint8_t>(y, x) = idx(c);
            break;
          }
        }
      }
    }
  }
  /// A walkway polyline through `points`.
  void path(const std::vector<cv::Point>& points, int width, std::initializer_list<C> over) {
    for (std::size_t i = 1; i < points.size(); ++i) {
      const cv::Point a = points[i - 1];
      const cv::Point b = points[i];
      paint_over([&](cv::Mat& k) { cv::line(k, a, b, cv::Scalar(1), std::max(1, width)); }, over,
                 C::kPedestrianArea);
    }
  }
  void path(const std::vector<cv::Point>& points, int width) {
    path(points, width, {C::kGrass, C::kTreeFoliage, C::kPedestrianArea});
  }

  void add_road(Road road) { roads.push_back(road); }

  /// Paints every road added: sidewalks, then bike lanes, then carriageways, then the
  /// intersection zones where roads meet and the crossings along each road.
  void paint_roads() {
    for (const Road& rd : roads)
      line(rd.a, rd.b, rd.width + 2 * rd.bike + 2 * rd.sidewalk, C::kPedestrianArea);
    for (const Road& rd : roads) {
      if (rd.bike > 0) line(rd.a, rd.b, rd.width + 2 * rd.bike, C::kBicycleRoad);
    }
    for (const Road& rd : roads) line(rd.a, rd.b, rd.width, C::kVehicleRoad);
    for (std::size_t i = 0; i < roads.size(); ++i) {
      for (std::size_t j = i + 1; j < roads.size(); ++j) junction(roads[i], roads[j]);
    }
    for (const Road& rd : roads) {
      for (int k = 0; k < rd.crossings; ++k) {
        const double t = rng.uniform(0.12, 0.88);
        const cv::Point2d a(rd.a), b(rd.b);
        const cv::Point2d at_pt = a + t * (b - a);
        const cv::Point2d dir = (b - a) / std::max(1e-9, cv::norm(b - a));
        const cv::Point2d normal(-dir.y, dir.x);
        const double half = 0.5 * (rd.width + 2 * rd.bike) + 1;
        const cv::Point e0(at_pt + half * normal);
        const cv::Point e1(at_pt - half * normal);
        const int band = std::max(3, u(4));
        paint_over([&](cv::Mat& km) { cv::line(km, e0, e1, cv::Scalar(1), band); },
                   {C::kVehicleRoad, C::kBicycleRoad}, C::kIntersectionZone);
        // A short walkway joins the crossing's ends to whatever walkway is near.
        const double reach = half + rd.sidewalk + 6;
        path({e0, cv::Point(at_pt + reach * normal)}, band, {C::kGrass, C::kTreeFoliage});
        path({e1, cv::Point(at_pt - reach * normal)}, band, {C::kGrass, C::kTreeFoliage});
        crossing_ends.push_back({at_pt + reach * normal, normal, band});
        crossing_ends.push_back({at_pt - reach * normal, -normal, band});
      }
    }
    roads.clear();
  }

  void junction(const Road& r1, const Road& r2) {
    const cv::Point2d p1(r1.a), d1 = cv::Point2d(r1.b) - p1;
    const cv::Point2d p2(r2.a), d2 = cv::Point2d(r2.b) - p2;
    const double den = d1.x * d2.y - d1.y * d2.x;
    if (std::fabs(den) < 1e-9) return;
    const cv::Point2d w = p2 - p1;
    const double t = (w.x * d2.y - w.y * d2.x) / den;
    const double v = (w.x * d1.y - w.y * d1.x) / den;
    if (t < 0 || t > 1 || v < 0 || v > 1) return;
    const cv::Point c(p1 + t * d1);
    const int half = (std::max(r1.width, r2.width) + 2 * std::max(r1.bike, r2.bike)) / 2 + 1;
    paint_over(
        [&](cv::Mat& km) {
          cv::rectangle(km, cv::Rect(c - cv::Point(half, half), c + cv::Point(half, half)),
                        cv::Scalar(1), cv::FILLED);
        },
        {C::kVehicleRoad, C::kBicycleRoad}, C::kIntersectionZone);
  }

  /// A building with `entrances` doors on sides that face a walkway where there is one; each
  /// door gets a walkway out to the nearest paved cell.
  void building(cv::Point a, cv::Point b, int entrances) {
    a.x = std::clamp(a.x, 0, s - 1);
    a.y = std::clamp(a.y, 0, s - 1);
    b.x = std::clamp(b.x, 0, s);
    b.y = std::clamp(b.y, 0, s);
    if (b.x - a.x < 6 || b.y - a.y < 6) return;
    rect(a, b, C::kBuilding);
    buildings.push_back(cv::Rect(a, b));
    for (int e = 0; e < entrances; ++e) door(cv::Rect(a, b));
  }

  void door(const cv::Rect& box) {
    // Sides: 0 top, 1 bottom, 2 left, 3 right; prefer the one with paving closest outside.
    int best_side = rng.integer(0, 3);
    int best_dist = 1 << 20;
    for (int side = 0; side < 4; ++side) {
      const int d = paving_distance(box, side) + rng.integer(0, 6);
      if (d < best_dist) {
        best_dist = d;
        best_side = side;
      }
    }
    const bool horizontal = best_side < 2;
    const int len = horizontal ? box.width : box.height;
    const int w = std::min(len - 2, std::max(2, u(rng.uniform(3, 5))));
    if (w < 2) return;
    const int off = rng.integer(1, std::max(1, len - w - 1));
    cv::Point d0, d1, out_from, dir;
    switch (best_side) {
      case 0:
        d0 = {box.x + off, box.y};
        d1 = {box.x + off + w, box.y + 2};
        out_from = {box.x + off + w / 2, box.y - 1};
        dir = {0, -1};
        break;
      case 1:
        d0 = {box.x + off, box.y + box.height - 2};
        d1 = {box.x + off + w, box.y + box.height};
        out_from = {box.x + off + w / 2, box.y + box.height};
        dir = {0, 1};
        break;
      case 2:
        d0 = {box.x, box.y + off};
        d1 = {box.x + 2, box.y + off + w};
        out_from = {box.x - 1, box.y + off + w / 2};
        dir = {-1, 0};
        break;
      default:
        d0 = {box.x + box.width - 2, box.y + off};
        d1 = {box.x + box.width, box.y + off + w};
        out_from = {box.x + box.width, box.y + off + w / 2};
        dir = {1, 0};
        break;
    }
    rect(d0, d1, C::kEntrance);
    const cv::Point inner = out_from - dir;
    if (inside(inner.y, inner.x)) doors.push_back(inner);
    // Walkway out until paving (or 30 cells).
    cv::Point q = out_from;
    std::vector<cv::Point> walk{out_from};
    for (int k = 0; k < u(30) && inside(q.y, q.x); ++k) {
      const std::uint8_t c = at(q.y, q.x);
      if (c == idx(C::kPedestrianArea) || c == idx(C::kIntersectionZone) ||
          c == idx(C::kShadedArea))
        break;
      if (c == idx(C::kVehicleRoad) || c == idx(C::kBuilding)) break;
      q += dir;
    }
    walk.push_back(q);
    path(walk, std::max(2, w - 1), {C::kGrass, C::kTreeFoliage});
    door_steps.push_back({out_from, dir, w});
  }

  int paving_distance(const cv::Rect& box, int side) const {
    const cv::Point c(box.x + box.width / 2, box.y + box.height / 2);
    static const cv::Point kDir[4] = {{0, -1}, {0, 1}, {-1, 0}, {1, 0}};
    cv::Point q = side == 0   ? cv::Point(c.x, box.y - 1)
                  : side == 1 ? cv::Point(c.x, box.y + box.height)
                  : side == 2 ? cv::Point(box.x - 1, c.y)
                              : cv::Point(box.x + box.width, c.y);
    for (int d = 0; d < 60; ++d, q += kDir[side]) {
      if (!inside(q.y, q.x)) return 200 + d;  // the border: people come from there too
      const std::uint8_t k = at(q.y, q.x);
      if (k == idx(C::kPedestrianArea)) return d;
      if (k == idx(C::kBuilding) || k == idx(C::kVehicleRoad)) return 300;
    }
    return 100;
  }

  /// Joins each crossing's walkway stub to the paving it points at, if there is some within
  /// reach over grass (a crossing nobody can walk to would never be used).
  void connect_crossings() {
    for (const CrossingEnd& e : crossing_ends) {
      cv::Point2d q = e.at;
      bool found = false;
      for (int k = 0; k < u(45); ++k) {
        q += e.dir;
        const cv::Point c(q);
        if (!inside(c.y, c.x)) break;
        const std::uint8_t here = at(c.y, c.x);
        if (here == idx(C::kPedestrianArea) || here == idx(C::kShadedArea) ||
            here == idx(C::kEntrance)) {
          found = true;
          break;
        }
        if (here != idx(C::kGrass) && here != idx(C::kTreeFoliage)) break;
      }
      if (found) path({cv::Point(e.at), cv::Point(q)}, e.width, {C::kGrass, C::kTreeFoliage});
    }
  }

  struct CrossingEnd {
    cv::Point2d at;
    cv::Point2d dir;
    int width;
  };
  std::vector<CrossingEnd> crossing_ends;

  struct DoorStep {
    cv::Point at;
    cv::Point dir;
    int width;
  };

  cv::Mat m;
  int s;
  Rng& rng;
  std::vector<Road> roads;
  std::vector<cv::Rect> buildings;
  std::vector<cv::Point> doors;
  std::vector<DoorStep> door_steps;
  std::vector<cv::Rect> parking_lots;
  std::vector<cv::Point> seats;
};

Road make_road(Canvas& k, cv::Point a, cv::Point b, double bike_chance) {
  Road rd;
  rd.a = a;
  rd.b = b;
  rd.width = std::max(4, k.r(6, 10));
  rd.bike = k.rng.chance(bike_chance) ? std::max(2, k.r(2, 4)) : 0;
  rd.sidewalk = std::max(2, k.r(2.5, 5));
  rd.crossings = k.rng.integer(1, 3);
  return rd;
}

/// A parking lot with its edge walkway, a few parking bays as places.
void parking(Canvas& k, cv::Point a, cv::Point b) {
  a.x = std::clamp(a.x, 0, k.s - 1);
  a.y = std::clamp(a.y, 0, k.s - 1);
  b.x = std::clamp(b.x, 0, k.s);
  b.y = std::clamp(b.y, 0, k.s);
  if (b.x - a.x < 6 || b.y - a.y < 6) return;
  k.paint_over(
      [&](cv::Mat& km) {
        cv::rectangle(km, cv::Rect(a - cv::Point(2, 2), b + cv::Point(2, 2)), cv::Scalar(1),
                      cv::FILLED);
      },
      {C::kGrass, C::kTreeFoliage}, C::kPedestrianArea);
  k.rect(a, b, C::kParking);
  // A driving aisle through the longer side.
  const cv::Rect box(a, b);
  if (box.width >= box.height) {
    k.line({box.x, box.y + box.height / 2}, {box.x + box.width - 1, box.y + box.height / 2},
           std::max(2, k.u(4)), C::kVehicleRoad);
  } else {
    k.line({box.x + box.width / 2, box.y}, {box.x + box.width / 2, box.y + box.height - 1},
           std::max(2, k.u(4)), C::kVehicleRoad);
  }
  k.parking_lots.push_back(box);
}

/// Up to `n` buildings at random places whose footprint and a margin are still green.
void scatter_buildings(Canvas& k, int n, double wlo, double whi, double hlo, double hhi) {
  int placed = 0;
  for (int tries = 0; tries < 80 && placed < n; ++tries) {
    const int w = k.r(wlo, whi), h = k.r(hlo, hhi);
    const int x = k.rng.integer(0, std::max(1, k.s - w)),
              y = k.rng.integer(0, std::max(1, k.s - h));
    bool clear = true;
    for (int yy = y - 4; yy < y + h + 4 && clear; yy += 2) {
      for (int xx = x - 4; xx < x + w + 4 && clear; xx += 2) {
        if (k.inside(yy, xx) && k.at(yy, xx) != idx(C::kGrass) &&
            k.at(yy, xx) != idx(C::kTreeFoliage))
          clear = false;
      }
    }
    if (!clear) continue;
    k.building({x, y}, {x + w, y + h}, k.rng.integer(1, 3));
    ++placed;
  }
}

// --- the layout families --------------------------------------------------------------

void grid_blocks(Canvas& k) {
  const int y1 = k.r(50, 100);
  const int y2 = k.r(160, 215);
  const int x1 = k.r(70, 190);
  k.add_road(make_road(k, {-10, y1}, {k.s + 10, y1 + k.r(-12, 12)}, 0.6));
  if (k.rng.chance(0.7)) k.add_road(make_road(k, {-10, y2}, {k.s + 10, y2 + k.r(-12, 12)}, 0.4));
  k.add_road(make_road(k, {x1, -10}, {x1 + k.r(-15, 15), k.s + 10}, 0.5));
  k.paint_roads();
  // Buildings in the blocks, set back from the sidewalks.
  scatter_buildings(k, k.rng.integer(4, 7), 25, 60, 20, 50);
  for (int i = 0; i < 3; ++i) {
    k.path({k.p(k.rng.uniform(0, 256), k.rng.uniform(0, 256)),
            k.p(k.rng.uniform(0, 256), k.rng.uniform(0, 256))},
           std::max(2, k.r(2, 4)));
  }
}

void quad(Canvas& k) {
  const int m = k.r(45, 75);
  const cv::Point a(m, m), b(k.s - m, k.s - m);
  const int walk = std::max(2, k.r(3, 5));
  k.rect(a - cv::Point(walk, walk), b + cv::Point(walk, walk), C::kPedestrianArea);
  k.rect(a, b, C::kGrass);
  k.path({a, b}, walk);
  k.path({{a.x, b.y}, {b.x, a.y}}, walk);
  if (k.rng.chance(0.6)) k.path({{(a.x + b.x) / 2, a.y}, {(a.x + b.x) / 2, b.y}}, walk);
  const int depth = k.r(22, 38);
  const int gap = k.r(4, 10);
  // Buildings on three or four sides of the quad.
  const int sides = k.rng.integer(3, 4);
  const cv::Rect boxes[4] = {
      cv::Rect(cv::Point(a.x, a.y - walk - gap - depth), cv::Point(b.x, a.y - walk - gap)),
      cv::Rect(cv::Point(a.x, b.y + walk + gap), cv::Point(b.x, b.y + walk + gap + depth)),
      cv::Rect(cv::Point(a.x - walk - gap - depth, a.y), cv::Point(a.x - walk - gap, b.y)),
      cv::Rect(cv::Point(b.x + walk + gap, a.y), cv::Point(b.x + walk + gap + depth, b.y))};
  for (int i = 0; i < sides; ++i) {
    k.path({{boxes[i].x - 2, boxes[i].y + boxes[i].height / 2},
            {boxes[i].x + boxes[i].width + 2, boxes[i].y + boxes[i].height / 2}},
           walk);
    k.building(boxes[i].tl(), boxes[i].br(), k.rng.integer(2, 3));
  }
  const int ry = k.s - k.r(8, 14);
  k.add_road(make_road(k, {-10, ry}, {k.s + 10, ry}, 0.5));
  k.paint_roads();
  parking(k, {k.r(10, 60), ry - k.r(30, 40)}, {k.r(80, 120), ry - k.r(12, 16)});
}

void boulevard(Canvas& k) {
  const int y = k.r(100, 156);
  Road rd = make_road(k, {-10, y}, {k.s + 10, y + k.r(-30, 30)}, 1.0);
  rd.width = std::max(6, k.r(10, 14));
  rd.sidewalk = std::max(3, k.r(4, 7));
  rd.crossings = k.rng.integer(2, 4);
  k.add_road(rd);
  k.paint_roads();
  for (int side = 0; side < 2; ++side) {
    int x = k.r(0, 20);
    while (x < k.s - 20) {
      const int w = k.r(25, 55);
      const int h = k.r(25, 55);
      const int off = k.r(14, 28);
      const int y0 = side == 0 ? y - rd.width - off - h : y + rd.width + off;
      k.building({x, y0}, {x + w, y0 + h}, k.rng.integer(1, 2));
      const int gx = x + w + k.r(6, 12);
      k.path({{gx, side == 0 ? 0 : k.s - 1}, {gx, y}}, std::max(2, k.r(3, 5)));
      x = gx + k.r(8, 20);
    }
  }
}

void plaza(Canvas& k) {
  const cv::Point c = k.p(k.rng.uniform(100, 156), k.rng.uniform(100, 156));
  const int radius = k.r(30, 50);
  if (k.rng.chance(0.5)) {
    k.circle(c, radius, C::kPedestrianArea);
  } else {
    k.rect(c - cv::Point(radius, radius), c + cv::Point(radius, radius), C::kPedestrianArea);
  }
  k.circle(c, k.r(4, 8), C::kObstacle);  // a fountain
  const int rays = k.rng.integer(4, 6);
  const double phase = k.rng.uniform(0, 2 * M_PI);
  for (int i = 0; i < rays; ++i) {
    const double a = phase + 2 * M_PI * i / rays + k.rng.uniform(-0.2, 0.2);
    k.path({c, c + cv::Point(static_cast<int>(k.s * std::cos(a)),
                             static_cast<int>(k.s * std::sin(a)))},
           std::max(2, k.r(3, 6)));
  }
  for (int i = 0; i < 4; ++i) {  // buildings in some corners
    if (!k.rng.chance(0.7)) continue;
    const int w = k.r(30, 55), h = k.r(30, 55);
    const int x = (i % 2 == 0) ? k.r(4, 20) : k.s - w - k.r(4, 20);
    const int y = (i / 2 == 0) ? k.r(4, 20) : k.s - h - k.r(4, 20);
    k.building({x, y}, {x + w, y + h}, k.rng.integer(1, 3));
  }
  const int rx = k.r(6, 14);
  k.add_road(make_road(k, {rx, -10}, {rx, k.s + 10}, 0.5));
  k.paint_roads();
  for (int i = 0; i < k.rng.integer(4, 8); ++i) {  // benches round the plaza edge
    const double a = k.rng.uniform(0, 2 * M_PI);
    k.seats.push_back(c + cv::Point(static_cast<int>((radius - 4) * std::cos(a)),
                                    static_cast<int>((radius - 4) * std::sin(a))));
  }
}

void park(Canvas& k) {
  if (k.rng.chance(0.6)) {  // a pond
    const cv::Point c = k.p(k.rng.uniform(70, 190), k.rng.uniform(70, 190));
    cv::ellipse(k.m, c, cv::Size(k.r(12, 28), k.r(8, 18)), k.rng.uniform(0, 180), 0, 360,
                cv::Scalar(idx(C::kObstacle)), cv::FILLED);
  }
  const int paths = k.rng.integer(3, 5);
  for (int i = 0; i < paths; ++i) {
    std::vector<cv::Point> pts;
    const int edge = k.rng.integer(0, 3);
    const double t = k.rng.uniform(20, 236);
    pts.push_back(edge == 0   ? k.p(t, 0)
                  : edge == 1 ? k.p(t, 255)
                  : edge == 2 ? k.p(0, t)
                              : k.p(255, t));
    for (int w = 0; w < 3; ++w) pts.push_back(k.p(k.rng.uniform(40, 216), k.rng.uniform(40, 216)));
    const int edge2 = (edge + k.rng.integer(1, 3)) % 4;
    const double t2 = k.rng.uniform(20, 236);
    pts.push_back(edge2 == 0   ? k.p(t2, 0)
                  : edge2 == 1 ? k.p(t2, 255)
                  : edge2 == 2 ? k.p(0, t2)
                               : k.p(255, t2));
    k.path(pts, std::max(2, k.r(3, 4)), {C::kGrass, C::kTreeFoliage, C::kPedestrianArea});
  }
  const int x = k.r(60, 180), y = k.r(60, 180);
  k.building({x, y}, {x + k.r(14, 24), y + k.r(12, 20)}, k.rng.integer(1, 2));  // a kiosk
  const int ry = k.r(6, 14);
  k.add_road(make_road(k, {-10, ry}, {k.s + 10, ry + k.r(-6, 6)}, 0.7));
  k.paint_roads();
  for (int i = 0; i < k.rng.integer(40, 80); ++i) {
    k.paint_over(
        [&](cv::Mat& km) {
          cv::circle(km, k.p(k.rng.uniform(0, 256), k.rng.uniform(0, 256)), std::max(2, k.r(2, 6)),
                     cv::Scalar(1), cv::FILLED);
        },
        {C::kGrass}, C::kTreeFoliage);
  }
}

void courtyard(Canvas& k) {
  const int m = k.r(30, 55);
  const int ring = k.r(22, 34);
  const cv::Point a(m, m), b(k.s - m, k.s - m);
  k.rect(a - cv::Point(5, 5), b + cv::Point(5, 5), C::kPedestrianArea);  // the walkway round it
  k.building(a, b, k.rng.integer(3, 4));
  const cv::Point ia = a + cv::Point(ring, ring), ib = b - cv::Point(ring, ring);
  k.rect(ia, ib, C::kGrass);
  k.path({ia, ib}, std::max(2, k.r(3, 5)));
  k.path({{ia.x, (ia.y + ib.y) / 2}, {ib.x, (ia.y + ib.y) / 2}}, std::max(2, k.r(3, 5)));
  // Inner doors, and passages through the ring.
  for (int i = 0; i < k.rng.integer(2, 3); ++i) {
    const int x = k.rng.integer(ia.x + 4, std::max(ia.x + 5, ib.x - 8));
    const int w = std::max(2, k.r(3, 4));
    k.rect({x, ia.y - 2}, {x + w, ia.y}, C::kEntrance);
    k.doors.push_back({x + w / 2, ia.y - 1});
  }
  const int px = k.rng.integer(ia.x + 4, std::max(ia.x + 5, ib.x - 10));
  k.rect({px, ib.y}, {px + std::max(3, k.r(5, 7)), b.y}, C::kPedestrianArea);  // a passage
  for (int i = 0; i < k.rng.integer(6, 14); ++i) {
    k.paint_over(
        [&](cv::Mat& km) {
          cv::circle(km, cv::Point(k.rng.integer(ia.x, ib.x), k.rng.integer(ia.y, ib.y)),
                     std::max(2, k.r(3, 5)), cv::Scalar(1), cv::FILLED);
        },
        {C::kGrass}, C::kTreeFoliage);
  }
  k.add_road(make_road(k, {-10, k.s - m / 2}, {k.s + 10, k.s - m / 2}, 0.6));
  if (k.rng.chance(0.5)) k.add_road(make_road(k, {m / 2, -10}, {m / 2, k.s + 10}, 0.3));
  k.paint_roads();
}

void parking_campus(Canvas& k) {
  const bool left = k.rng.chance(0.5);
  const int lw = k.r(70, 100);
  const int x0 = left ? k.r(6, 14) : k.s - lw - k.r(6, 14);
  const int y0 = k.r(30, 60);
  const int y1 = k.s - k.r(30, 60);
  parking(k, {x0, y0}, {x0 + lw, y1});
  const int ry = k.r(12, 22);
  k.add_road(make_road(k, {-10, ry}, {k.s + 10, ry}, 0.5));
  k.add_road(make_road(k, {x0 + lw / 2, -10}, {x0 + lw / 2, y0 + 4}, 0.0));
  k.paint_roads();
  const int bx = left ? x0 + lw + k.r(30, 50) : k.r(20, 50);
  const int bw = k.r(45, 80);
  const int by = k.r(70, 110);
  k.building({bx, by}, {bx + bw, by + k.r(45, 80)}, k.rng.integer(2, 3));
  const int lane_x = left ? x0 + lw + 3 : x0 - 3;
  k.path({{lane_x, y0}, {lane_x, y1}}, std::max(2, k.r(3, 5)));
  for (int i = 0; i < 3; ++i)
    k.path({{lane_x, k.rng.integer(y0, y1)}, {bx + bw / 2, by + k.r(0, 60)}},
           std::max(2, k.r(3, 5)));
}

void terraces(Canvas& k) {
  const int levels = k.rng.integer(2, 3);
  std::vector<int> walls;
  for (int i = 1; i <= levels; ++i) walls.push_back(k.s * i / (levels + 1) + k.r(-12, 12));
  // Walkways along each terrace.
  for (int y : walls)
    k.path({{0, y - k.r(8, 14)}, {k.s - 1, y - k.r(8, 14)}}, std::max(2, k.r(3, 5)));
  for (int y : walls)
    k.line({0, y}, {k.s - 1, y}, std::max(2, k.u(3)), C::kObstacle);  // retaining wall
  // Stairs through each wall, walkways joining them.
  for (int y : walls) {
    for (int i = 0; i < k.rng.integer(1, 3); ++i) {
      const int x = k.r(20, 236);
      const int w = std::max(3, k.r(5, 9));
      k.path({{x + w / 2, y - k.u(16)}, {x + w / 2, y + k.u(16)}}, w, {C::kGrass, C::kTreeFoliage});
      k.rect({x, y - k.u(5)}, {x + w, y + k.u(5)}, C::kStairs);
    }
  }
  for (int i = 0; i < k.rng.integer(3, 5); ++i) {
    const int w = k.r(25, 45), h = k.r(14, 24);
    const int band = k.rng.integer(0, levels);
    const int top = band == 0 ? 0 : walls[static_cast<std::size_t>(band - 1)];
    const int bottom = band == levels ? k.s : walls[static_cast<std::size_t>(band)];
    if (bottom - top < h + 24) continue;
    const int x = k.rng.integer(0, std::max(1, k.s - w));
    const int y = top + (bottom - top - h) / 2;
    bool clear = true;
    for (int yy = y; yy < y + h && clear; ++yy) {
      for (int xx = x; xx < x + w && clear; ++xx)
        clear = k.at(yy, xx) == idx(C::kGrass) || k.at(yy, xx) == idx(C::kTreeFoliage);
    }
    if (clear) k.building({x, y}, {x + w, y + h}, k.rng.integer(1, 2));
  }
  const int rx = k.s - k.r(8, 14);
  k.add_road(make_road(k, {rx, -10}, {rx, k.s + 10}, 0.6));
  k.paint_roads();
}

void bike_corridor(Canvas& k) {
  std::vector<cv::Point> lane{k.p(0, k.rng.uniform(40, 216))};
  for (int i = 1; i <= 4; ++i) lane.push_back(k.p(64.0 * i, k.rng.uniform(60, 196)));
  const int bw = std::max(3, k.r(4, 7));
  for (std::size_t i = 1; i < lane.size(); ++i) k.line(lane[i - 1], lane[i], bw, C::kBicycleRoad);
  for (int i = 0; i < k.rng.integer(3, 5); ++i) {  // walkways across the lane
    const int x = k.r(20, 236);
    k.path({{x, 0}, {x + k.r(-40, 40), k.s - 1}}, std::max(2, k.r(3, 4)),
           {C::kGrass, C::kTreeFoliage, C::kPedestrianArea});
  }
  scatter_buildings(k, k.rng.integer(3, 6), 25, 50, 20, 40);
  const int ry = k.s - k.r(8, 14);
  k.add_road(make_road(k, {-10, ry}, {k.s + 10, ry}, 0.2));
  k.paint_roads();
}

using Family = void (*)(Canvas&);
const std::vector<std::pair<std::string, Family>>& families() {
  static const std::vector<std::pair<std::string, Family>> kFamilies = {
      {"grid_blocks", grid_blocks},
      {"quad", quad},
      {"boulevard", boulevard},
      {"plaza", plaza},
      {"park", park},
      {"courtyard", courtyard},
      {"parking_campus", parking_campus},
      {"terraces", terraces},
      {"bike_corridor", bike_corridor}};
  return kFamilies;
}

// --- what every scene gets after its family ----------------------------------------------

bool paved(std::uint8_t c) { return c == idx(C::kPedestrianArea); }

void furnish(Canvas& k) {
  k.connect_crossings();
  // Steps in front of some doors.
  for (const auto& d : k.door_steps) {
    if (!k.rng.chance(0.35)) continue;
    const cv::Point side(d.dir.y != 0 ? 1 : 0, d.dir.x != 0 ? 1 : 0);
    const cv::Point a = d.at - side * (d.width / 2);
    const cv::Point b = d.at + side * (d.width - d.width / 2) + d.dir * 3;
    k.paint_over(
        [&](cv::Mat& km) {
          cv::rectangle(km,
                        cv::Rect(cv::Point(std::min(a.x, b.x), std::min(a.y, b.y)),
                                 cv::Point(std::max(a.x, b.x) + 1, std::max(a.y, b.y) + 1)),
                        cv::Scalar(1), cv::FILLED);
        },
        {C::kPedestrianArea, C::kGrass}, C::kStairs);
  }
  // Shade: paving within a few cells on the sun-far side (+x, +y) of each building.
  for (const cv::Rect& b : k.buildings) {
    const int depth = std::max(2, k.r(3, 7));
    k.paint_over(
        [&](cv::Mat& km) {
          cv::rectangle(km, cv::Rect(b.x + 2, b.y + b.height, b.width + depth, depth),
                        cv::Scalar(1), cv::FILLED);
          cv::rectangle(km, cv::Rect(b.x + b.width, b.y + 2, depth, b.height + depth),
                        cv::Scalar(1), cv::FILLED);
        },
        {C::kPedestrianArea}, C::kShadedArea);
  }
  // Trees on grass, some over the edge of a walkway.
  for (int i = 0; i < k.rng.integer(12, 30); ++i) {
    const cv::Point c(k.rng.integer(0, k.s - 1), k.rng.integer(0, k.s - 1));
    if (k.at(c.y, c.x) != idx(C::kGrass)) continue;
    const int radius = std::max(2, k.r(2, 5));
    k.paint_over([&](cv::Mat& km) { cv::circle(km, c, radius, cv::Scalar(1), cv::FILLED); },
                 {C::kGrass, C::kPedestrianArea}, C::kTreeFoliage);
  }
  // Sitting areas beside walkways (on the grass next to a paved cell).
  const int want_seats = k.rng.integer(3, 7);
  for (int tries = 0; tries < 400 && static_cast<int>(k.seats.size()) < want_seats + 8; ++tries) {
    const int y = k.rng.integer(2, k.s - 3), x = k.rng.integer(2, k.s - 3);
    if (!paved(k.at(y, x)) || k.at(y, x + 2) != idx(C::kGrass)) continue;
    k.seats.push_back({x + 2, y});
    if (static_cast<int>(k.seats.size()) >= want_seats) break;
  }
  std::vector<cv::Point> seat_cells;
  for (const cv::Point& s : k.seats) {
    const int w = std::max(2, k.u(3)), h = std::max(3, k.u(5));
    k.paint_over(
        [&](cv::Mat& km) {
          cv::rectangle(km, cv::Rect(s.x, s.y - h / 2, w, h), cv::Scalar(1), cv::FILLED);
        },
        {C::kGrass, C::kPedestrianArea, C::kTreeFoliage}, C::kSittingArea);
    if (k.inside(s.y, s.x) && k.at(s.y, s.x) == idx(C::kSittingArea)) seat_cells.push_back(s);
  }
  k.seats = seat_cells;
  // Obstacles: bins, lamp posts, planters on paving and grass.
  for (int i = 0; i < k.rng.integer(10, 25); ++i) {
    const int y = k.rng.integer(0, k.s - 2), x = k.rng.integer(0, k.s - 2);
    const std::uint8_t c = k.at(y, x);
    if (c != idx(C::kPedestrianArea) && c != idx(C::kGrass)) continue;
    const int w = k.rng.integer(1, 3);
    k.paint_over(
        [&](cv::Mat& km) { cv::rectangle(km, cv::Rect(x, y, w, w), cv::Scalar(1), cv::FILLED); },
        {C::kPedestrianArea, C::kGrass}, C::kObstacle);
  }
  // Every class at least once: what a family did not draw is added in a small form.
  const auto count = [&](C c) { return cv::countNonZero(k.m == idx(c)); };
  if (count(C::kParking) == 0) {
    const int x = k.rng.integer(8, k.s - 60), y = k.rng.integer(8, k.s - 40);
    parking(k, {x, y}, {x + k.r(25, 40), y + k.r(14, 22)});
  }
  if (count(C::kBicycleRoad) == 0 || count(C::kVehicleRoad) == 0 ||
      count(C::kIntersectionZone) == 0) {
    Road rd = make_road(k, {-10, k.r(4, 10)}, {k.s + 10, k.r(4, 10)}, 1.0);
    rd.bike = std::max(2, rd.bike);
    rd.crossings = std::max(1, rd.crossings);
    k.add_road(rd);
    k.paint_roads();
  }
  if (count(C::kStairs) == 0) {
    for (int tries = 0; tries < 2000; ++tries) {
      const int y = k.rng.integer(2, k.s - 6), x = k.rng.integer(2, k.s - 6);
      if (paved(k.at(y, x))) {
        k.paint_over(
            [&](cv::Mat& km) {
              cv::rectangle(km, cv::Rect(x, y, 4, 4), cv::Scalar(1), cv::FILLED);
            },
            {C::kPedestrianArea}, C::kStairs);
        break;
      }
    }
  }
  if (count(C::kShadedArea) == 0 || count(C::kSittingArea) == 0 || count(C::kBuilding) == 0 ||
      count(C::kEntrance) == 0 || count(C::kTreeFoliage) == 0 || count(C::kObstacle) == 0 ||
      count(C::kPedestrianArea) == 0 || count(C::kGrass) == 0) {
    // A small pavilion: a building with a door, shade, a bench, a tree and a bin.
    const int x = k.rng.integer(20, k.s - 50), y = k.rng.integer(30, k.s - 50);
    k.rect({x - 6, y - 6}, {x + 30, y + 26}, C::kPedestrianArea);
    k.building({x, y}, {x + 16, y + 12}, 1);
    k.rect({x + 16, y + 2}, {x + 20, y + 16}, C::kShadedArea);
    k.rect({x + 2, y + 18}, {x + 5, y + 22}, C::kSittingArea);
    k.seats.push_back({x + 3, y + 20});
    k.circle({x + 26, y + 22}, 3, C::kTreeFoliage);
    k.rect({x - 5, y - 5}, {x - 3, y - 3}, C::kObstacle);
    k.rect({x + 28, y - 5}, {x + 30, y}, C::kGrass);
  }
}

std::vector<Place> collect_places(const Canvas& k) {
  std::vector<Place> places;
  for (const cv::Point& d : k.doors) {
    if (k.inside(d.y, d.x) && k.at(d.y, d.x) == idx(C::kEntrance)) {
      places.push_back({PlaceKind::kEntrance, d.y, d.x, 3.0});
    }
  }
  for (const cv::Point& s : k.seats) places.push_back({PlaceKind::kSitting, s.y, s.x, 1.0});
  for (const cv::Rect& lot : k.parking_lots) {
    for (int i = 0; i < 4; ++i) {
      const int y = lot.y + 1 + static_cast<int>((lot.height - 2) * (i % 2 == 0 ? 0.2 : 0.8));
      const int x = lot.x + 1 + static_cast<int>((lot.width - 2) * (i < 2 ? 0.25 : 0.75));
      if (k.inside(y, x) && k.at(y, x) == idx(C::kParking))
        places.push_back({PlaceKind::kParking, y, x, 1.5});
    }
  }
  // Border: the middle of each run of paved, bike, road or crossing cells along each edge.
  auto usable = [](std::uint8_t c) {
    return c == idx(C::kPedestrianArea) || c == idx(C::kBicycleRoad) || c == idx(C::kShadedArea) ||
           c == idx(C::kIntersectionZone) || c == idx(C::kVehicleRoad);
  };
  const int s = k.s;
  for (int edge = 0; edge < 4; ++edge) {
    int run_start = -1;
    std::uint8_t run_class = 0;
    for (int i = 0; i <= s; ++i) {
      const int row = edge == 0 ? 0 : edge == 1 ? s - 1 : i;
      const int col = edge == 2 ? 0 : edge == 3 ? s - 1 : i;
      const bool ok = i < s && usable(k.at(row, col));
      const std::uint8_t cls = i < s ? k.at(row, col) : 255;
      const bool same = ok && run_start >= 0 &&
                        (cls == run_class || (paved(cls) && run_class == idx(C::kShadedArea)) ||
                         (cls == idx(C::kShadedArea) && paved(run_class)));
      if (run_start >= 0 && !same) {
        const int mid = (run_start + i - 1) / 2;
        places.push_back({PlaceKind::kBorder,
                          edge == 0   ? 0
                          : edge == 1 ? s - 1
                                      : mid,
                          edge == 2   ? 0
                          : edge == 3 ? s - 1
                                      : mid,
                          2.0});
        run_start = -1;
      }
      if (ok && run_start < 0) {
        run_start = i;
        run_class = cls;
      }
    }
  }
  return places;
}

}  // namespace

const char* place_kind_name(PlaceKind kind) {
  switch (kind) {
    case PlaceKind::kEntrance: return "entrance";
    case PlaceKind::kParking: return "parking";
    case PlaceKind::kSitting: return "sitting";
    case PlaceKind::kBorder: return "border";
  }
  return "?";
}

const std::vector<std::string>& campus_layouts() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const auto& f : families()) names.push_back(f.first);
    return names;
  }();
  return kNames;
}

CampusScene generate_campus(const std::string& layout, const CampusConfig& config, Rng& rng) {
  HARC_THROW_UNLESS(config.size >= 64 && config.size <= 2048, config.size);
  HARC_THROW_UNLESS(std::isfinite(config.resolution) && config.resolution > 0.0, config.resolution);
  Family family = nullptr;
  for (const auto& f : families()) {
    if (f.first == layout) family = f.second;
  }
  HARC_THROW_UNLESS(family != nullptr, layout);

  Canvas k(config.size, rng);
  family(k);
  furnish(k);
  std::vector<Place> places = collect_places(k);
  for (Place& p : places) p.popularity *= std::exp(rng.normal(0.0, 0.5));

  // One of the 8 symmetries of the square: transpose, then flip rows and/or columns.
  const int sym = rng.integer(0, 7);
  cv::Mat m = k.m;
  const int s = config.size;
  if ((sym & 4) != 0) m = m.t();
  if ((sym & 1) != 0) cv::flip(m, m, 0);
  if ((sym & 2) != 0) cv::flip(m, m, 1);
  for (Place& p : places) {
    if ((sym & 4) != 0) std::swap(p.row, p.col);
    if ((sym & 1) != 0) p.row = s - 1 - p.row;
    if ((sym & 2) != 0) p.col = s - 1 - p.col;
  }

  CampusScene scene;
  scene.layout = layout;
  scene.map.width = s;
  scene.map.height = s;
  scene.map.resolution = config.resolution;
  scene.map.cells.assign(m.begin<std::uint8_t>(), m.end<std::uint8_t>());
  scene.places = std::move(places);
  return scene;
}

}  // namespace harc::semantic_prior
