// roadmap.hpp: PRM density and validity, seeded determinism, shortest paths and reference
// plans on hand-made maps.
#include "harc/walker_arbitration/roadmap.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>
#include <cstring>

#include "test_maps.hpp"

using namespace harc::walker_arbitration;
using harc::walker_arbitration::test::room;

namespace {

double length(const std::vector<Point2>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i)
    l += std::hypot(p[i].x - p[i - 1].x, p[i].y - p[i - 1].y);
  return l;
}

/// A 10 × 6 m room with a wall at x ∈ [4.8, 5.2) from the floor up to y = 4: the way from
/// the left half to the right half goes over the wall's end (gap 4 … 6).
OccupancyMap wall_room() { return room(10.0, 6.0, {{4.8, 0.0, 5.2, 4.0}}); }

}  // namespace

TEST(Roadmap, HasFourNodesPerSquareMetreOfValidFreeSpace) {
  const OccupancyMap map = wall_room();
  const Roadmap rm = build_roadmap(map);
  std::size_t valid = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      valid += map.is_free({x, y}) && map.clearance({x, y}) >= 0.4;
  EXPECT_DOUBLE_EQ(rm.free_area_m2, valid * 0.05 * 0.05);
  EXPECT_EQ(rm.nodes.size(), static_cast<std::size_t>(std::round(4.0 * rm.free_area_m2)));
  // Most of the room (10 × 6 minus the wall and the 0.4 m margin) is valid.
  EXPECT_GT(rm.free_area_m2, 35.0);
  EXPECT_LT(rm.free_area_m2, 45.0);
  EXPECT_GT(rm.edges.size(), rm.nodes.size());  // a connected PRM has more edges than nodes
}

TEST(Roadmap, NoNodeOrEdgeLiesInAnOccupiedOrTooCloseCell) {
  const OccupancyMap map = wall_room();
  const Roadmap rm = build_roadmap(map);
  for (const Point2& n : rm.nodes) {
    ASSERT_TRUE(map.free_at(n));
    ASSERT_GE(map.clearance_at(n), 0.4);
  }
  // Edges checked ten times finer than the PRM's half-cell motion check: a segment may clip
  // the corner of a cell between two of its checks, whose clearance is at most one cell less.
  for (const RoadmapEdge& e : rm.edges) {
    const Point2 a = rm.nodes[static_cast<std::size_t>(e.a)],
                 b = rm.nodes[static_cast<std::size_t>(e.b)];
    EXPECT_NEAR(e.length, std::hypot(a.x - b.x, a.y - b.y), 1e-12);
    for (int i = 0; i <= 200; ++i) {
      const double u = i / 200.0;
      const Point2 p{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
      ASSERT_TRUE(map.free_at(p)) << e.a << "-" << e.b;
      ASSERT_GE(map.clearance_at(p), 0.4 - 0.05 - 1e-9) << e.a << "-" << e.b;
    }
  }
}

TEST(Roadmap, IsBitIdenticalForTheSameSeedAndDiffersForAnother) {
  const OccupancyMap map = wall_room();
  RoadmapOptions o;
  o.seed = 7;
  const Roadmap a = build_roadmap(map, o), b = build_roadmap(map, o);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  ASSERT_EQ(a.edges.size(), b.edges.size());
  EXPECT_EQ(std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(Point2)), 0);
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(a.edges[i].a, b.edges[i].a);
    EXPECT_EQ(a.edges[i].b, b.edges[i].b);
  }
  o.seed = 8;
  const Roadmap c = build_roadmap(map, o);
  ASSERT_EQ(c.nodes.size(), a.nodes.size());  // the count depends on the map only
  EXPECT_NE(std::memcmp(a.nodes.data(), c.nodes.data(), a.nodes.size() * sizeof(Point2)), 0);
}

TEST(Roadmap, RejectsBadOptionsAndBoundsTheNodeCount) {
  const OccupancyMap map = wall_room();
  RoadmapOptions o;
  o.density = 0.0;
  EXPECT_THROW(build_roadmap(map, o), harc::InvalidArgument);
  o = {};
  o.clearance = -1.0;
  EXPECT_THROW(build_roadmap(map, o), harc::InvalidArgument);
  o = {};
  o.max_nodes = 10;
  EXPECT_THROW(build_roadmap(map, o), harc::ConfigError);
}

TEST(ShortestPath, GoesRoundTheWallAndIsNearlyTheGeodesic) {
  const OccupancyMap map = wall_room();
  const Roadmap rm = build_roadmap(map);
  const Point2 start{2.0, 1.5}, goal{8.0, 1.5};
  const std::vector<Point2> path = shortest_path(rm, map, start, goal);
  ASSERT_GE(path.size(), 3u);
  EXPECT_DOUBLE_EQ(path.front().x, start.x);
  EXPECT_DOUBLE_EQ(path.back().y, goal.y);
  double highest = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_TRUE(clear_segment(map, path[i - 1], path[i], 0.4)) << i;
    highest = std::max(highest, path[i].y);
  }
  EXPECT_GT(highest, 4.0 + 0.4 - 0.05);  // over the wall's end, keeping the margin
  // The geodesic with the 0.4 m margin passes the wall's corner at (5, 4.4) or higher.
  const double geodesic = 2 * std::hypot(5.0 - 2.0, 4.4 - 1.5);
  EXPECT_GE(length(path), geodesic - 0.2);
  EXPECT_LE(length(path), 1.25 * geodesic);
}

TEST(ShortestPath, IsTheStraightLineWhenItIsClearAndEmptyWhenNothingJoins) {
  const OccupancyMap map = wall_room();
  const Roadmap rm = build_roadmap(map);
  const auto direct = shortest_path(rm, map, {1.0, 5.0}, {9.0, 5.0});
  ASSERT_EQ(direct.size(), 2u);
  // A closed room cut in two: no path across.
  const OccupancyMap split = room(10.0, 6.0, {{4.8, 0.0, 5.2, 6.0}});
  const Roadmap rs = build_roadmap(split);
  EXPECT_TRUE(shortest_path(rs, split, {2.0, 3.0}, {8.0, 3.0}).empty());
}

TEST(PlanReference, GivesAClearG2CurveFromTheStartPoseToTheGoal) {
  const OccupancyMap map = wall_room();
  const Roadmap rm = build_roadmap(map);
  const Pose2 start{2.0, 1.5, 0.3};
  const Point2 goal{8.0, 1.5};
  const ReferencePlan plan = plan_reference(rm, map, start, goal);
  ASSERT_EQ(plan.status, PlanStatus::kOk) << to_string(plan.status);
  ASSERT_TRUE(plan.curve);
  const CurveState first = plan.curve->at(0.0), last = plan.curve->at(plan.curve->length());
  EXPECT_NEAR(first.x, start.x, 1e-9);
  EXPECT_NEAR(first.y, start.y, 1e-9);
  EXPECT_NEAR(first.theta, start.theta, 1e-9);
  EXPECT_NEAR(last.x, goal.x, 1e-6);
  EXPECT_NEAR(last.y, goal.y, 1e-6);
  EXPECT_LE(plan.curve->max_curvature_jump(), 1e-6);
  EXPECT_GE(plan.min_clearance, PlanOptions{}.curve_clearance);
  for (const CurveState& c : plan.curve->sample(0.02)) {
    ASSERT_TRUE(map.free_at({c.x, c.y}));
    ASSERT_GE(map.clearance_at({c.x, c.y}), PlanOptions{}.curve_clearance - 0.05);
  }
  EXPECT_LE(plan.waypoints.size(), plan.roadmap_path.size());
}

TEST(PlanReference, ReportsStartAndGoalNotFreeAndNoPathAsStatuses) {
  const OccupancyMap map = wall_room();
  const Roadmap rm = build_roadmap(map);
  EXPECT_EQ(plan_reference(rm, map, Point2{5.0, 2.0}, Point2{8.0, 1.5}).status,
            PlanStatus::kStartNotFree);  // inside the wall
  EXPECT_EQ(plan_reference(rm, map, Point2{2.0, 1.5}, Point2{0.1, 1.5}).status,
            PlanStatus::kGoalNotFree);  // against the outer wall
  EXPECT_EQ(plan_reference(rm, map, Point2{2.0, 1.5}, Point2{20.0, 1.5}).status,
            PlanStatus::kGoalNotFree);  // off the map
  const OccupancyMap split = room(10.0, 6.0, {{4.8, 0.0, 5.2, 6.0}});
  const Roadmap rs = build_roadmap(split);
  EXPECT_EQ(plan_reference(rs, split, Point2{2.0, 3.0}, Point2{8.0, 3.0}).status,
            PlanStatus::kNoPath);
  EXPECT_THROW(plan_reference(rm, map, Point2{NAN, 1.0}, Point2{8.0, 1.5}), harc::InvalidArgument);
}

TEST(Roadmap, KeepsOffDangerousCellsAndPlansRoundThem) {
  // Stairs across the middle of the room but for a 2 m passage at the top.
  const OccupancyMap map = room(10.0, 6.0, {}, {{4.0, 0.0, 6.0, 4.0}});
  const Roadmap rm = build_roadmap(map);
  ASSERT_GT(rm.nodes.size(), 50u);
  for (const Point2& n : rm.nodes) ASSERT_FALSE(map.dangerous_at(n)) << n.x << " " << n.y;
  for (const RoadmapEdge& e : rm.edges)
    ASSERT_TRUE(clear_segment(map, rm.nodes[static_cast<std::size_t>(e.a)],
                              rm.nodes[static_cast<std::size_t>(e.b)], 0.0));
  const ReferencePlan plan = plan_reference(rm, map, Point2{2.0, 1.5}, Point2{8.0, 1.5});
  ASSERT_EQ(plan.status, PlanStatus::kOk) << to_string(plan.status);
  for (const CurveState& c : plan.curve->sample(0.02)) ASSERT_FALSE(map.dangerous_at({c.x, c.y}));
  EXPECT_EQ(plan_reference(rm, map, Point2{5.0, 2.0}, Point2{8.0, 1.5}).status,
            PlanStatus::kStartNotFree);  // on the stairs
}
