#include "harc/walker_can_sim/user_route.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_maps.hpp"

namespace harc::walker_can_sim {
namespace {

using walker_arbitration::CellIndex;
using walker_arbitration::OccupancyMap;
using walker_arbitration::Point2;

double max_y(const OccupancyMap& map, const GridRoute& r) {
  double y = -1e9;
  for (CellIndex c : r.cells) y = std::max(y, map.center(c).y);
  return y;
}

double least_clearance(const OccupancyMap& map, const GridRoute& r) {
  double least = 1e9;
  for (std::size_t i = 1; i + 1 < r.cells.size(); ++i)
    least = std::min(least, map.clearance(r.cells[i]));
  return least;
}

double length(const OccupancyMap& map, const GridRoute& r) {
  double s = 0.0;
  for (std::size_t i = 1; i < r.cells.size(); ++i) {
    const Point2 a = map.center(r.cells[i - 1]), b = map.center(r.cells[i]);
    s += std::hypot(a.x - b.x, a.y - b.y);
  }
  return s;
}

double length(const std::vector<Point2>& pts) {
  double s = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    s += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
  return s;
}

// A wall across a 12 m × 10 m room at x = 6 m with a narrow door on the direct line
// (1 m, y 4.5–5.5) and a wide opening near the top (y 6.5–9.5).
OccupancyMap two_doors() {
  return testing::room(12, 10, {{5.9, 0.0, 6.1, 4.5}, {5.9, 5.5, 6.1, 6.5}, {5.9, 9.5, 6.1, 10}});
}

TEST(GridPlanner, KeepsItsClearancePreferenceOnAHandMadeMap) {
  const OccupancyMap map = two_doors();
  GridPlannerParams person;  // walls cost: the wide opening, a detour
  const GridRoute wide = plan_grid_route(map, {2.0, 5.0}, {10.0, 5.0}, person);
  ASSERT_EQ(wide.status, RouteStatus::kFound);
  EXPECT_GT(max_y(map, wide), 6.5) << "through the wide opening";
  EXPECT_GE(least_clearance(map, wide), person.hard_clearance_m);

  GridPlannerParams indifferent = person;
  indifferent.wall_aversion = 0.0;  // the shortest path: the narrow door
  const GridRoute narrow = plan_grid_route(map, {2.0, 5.0}, {10.0, 5.0}, indifferent);
  ASSERT_EQ(narrow.status, RouteStatus::kFound);
  EXPECT_LT(max_y(map, narrow), 5.6);
  EXPECT_LT(length(map, narrow) + 1.0, length(map, wide)) << "the wide opening is a detour";
  EXPECT_LT(narrow.cost, wide.cost) << "costs are lengths when walls are indifferent";
  EXPECT_GE(least_clearance(map, narrow), person.hard_clearance_m);

  GridPlannerParams wider_walker = person;
  wider_walker.hard_clearance_m = 0.6;  // the narrow door is too narrow for it
  const GridRoute forced = plan_grid_route(map, {2.0, 5.0}, {10.0, 5.0}, wider_walker);
  ASSERT_EQ(forced.status, RouteStatus::kFound);
  EXPECT_GT(max_y(map, forced), 6.5);
}

TEST(GridPlanner, ReportsBlockedEndsAndNoPath) {
  const OccupancyMap map = testing::room(10, 6, {{5.0, 0.0, 5.2, 6.0}});  // a closed wall
  const GridPlannerParams p;
  EXPECT_EQ(plan_grid_route(map, {2, 3}, {8, 3}, p).status, RouteStatus::kNoPath);
  EXPECT_EQ(plan_grid_route(map, {5.1, 3}, {2, 3}, p).status, RouteStatus::kStartBlocked);
  EXPECT_EQ(plan_grid_route(map, {2, 3}, {5.1, 3}, p).status, RouteStatus::kGoalBlocked);
  EXPECT_EQ(plan_grid_route(map, {2, 3}, {20, 3}, p).status, RouteStatus::kGoalBlocked);
}

TEST(GridPlanner, FindsRoutesOnTheShippedMaps) {
  struct Case {
    const char* map;
    Point2 start, goal;
  };
  const Case cases[] = {
      {"deploy/maps/crossing_corridors.yaml", {1.0, 3.7}, {3.7, 6.6}},   // west arm → north arm
      {"deploy/maps/crossing_corridors.yaml", {3.7, 0.8}, {6.6, 3.7}},   // south arm → east arm
      {"deploy/maps/department_floor.yaml", {10.0, 7.0}, {35.0, 12.0}},  // the loop → the hall
      {"deploy/maps/department_floor.yaml", {7.0, 10.0}, {24.0, 17.0}},  // west arm → north arm
  };
  const GridPlannerParams p;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.map);
    const OccupancyMap map = OccupancyMap::load(c.map);
    const GridRoute r = plan_grid_route(map, c.start, c.goal, p);
    ASSERT_EQ(r.status, RouteStatus::kFound);
    EXPECT_GE(least_clearance(map, r), p.hard_clearance_m);
    double mean = 0.0;
    for (CellIndex cell : r.cells) {
      EXPECT_FALSE(map.is_dangerous(cell));
      mean += map.clearance(cell) / static_cast<double>(r.cells.size());
    }
    EXPECT_GT(mean, 0.75) << "the middle of 2 m corridors, not along a wall";
    std::mt19937_64 rng(7);
    const ShapedRoute shaped = shape_route(map, r, c.start, c.goal, p, RouteShapeParams{}, rng);
    EXPECT_DOUBLE_EQ(shaped.points.front().x, c.start.x);
    EXPECT_DOUBLE_EQ(shaped.points.back().y, c.goal.y);
    for (const Point2& q : shaped.points) EXPECT_GE(map.clearance_at(q), p.hard_clearance_m - 0.2);
    EXPECT_GT(length(shaped.points), std::hypot(c.goal.x - c.start.x, c.goal.y - c.start.y));
  }
}

TEST(UserRoute, KeepsALaneOffsetOfItsOwnFromTheStraightReference) {
  // The west → east corridor of the crossing: the straight reference is its centre, y = 3.7.
  const OccupancyMap map = OccupancyMap::load("deploy/maps/crossing_corridors.yaml");
  const GridPlannerParams p;
  const Point2 start{0.8, 3.7}, goal{6.6, 3.7};
  const GridRoute r = plan_grid_route(map, start, goal, p);
  ASSERT_EQ(r.status, RouteStatus::kFound);
  std::vector<double> means;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    const ShapedRoute shaped = shape_route(map, r, start, goal, p, RouteShapeParams{}, rng);
    double biggest = 0.0, mean = 0.0;
    int n = 0;
    for (const Point2& q : shaped.points) {
      if (q.x < 2.0 || q.x > 5.4) continue;  // past the fades at the ends
      biggest = std::max(biggest, std::fabs(q.y - 3.7));
      mean += q.y - 3.7;
      ++n;
    }
    ASSERT_GT(n, 20);
    EXPECT_GT(biggest, 0.06) << "seed " << seed << ": a lane of its own";
    means.push_back(mean / n);
  }
  const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
  EXPECT_GT(*hi - *lo, 0.1) << "different users walk different lanes";
}

}  // namespace
}  // namespace harc::walker_can_sim
