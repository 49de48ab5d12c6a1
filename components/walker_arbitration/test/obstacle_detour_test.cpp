#include "harc/walker_arbitration/obstacle_detour.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>
#include <limits>

using namespace harc::walker_arbitration;

namespace {

ClothoidSpline straight(double length) {
  return ClothoidSpline({Clothoid({0, 0, 0}, 0.0, 0.0, length)});
}

double min_edge_distance(const ClothoidSpline& path, const Circle& o) {
  double best = std::numeric_limits<double>::infinity();
  for (const CurveState& c : path.sample(0.01))
    best = std::min(best, std::hypot(c.x - o.center.x, c.y - o.center.y) - o.radius);
  return best;
}

TEST(Detour, ClearPathNeedsNone) {
  const ClothoidSpline ref = straight(10);
  EXPECT_EQ(plan_detour(ref, {0, 0, 0}, 0.0, {}, nullptr).status, DetourStatus::kClear);
  EXPECT_EQ(plan_detour(ref, {0, 0, 0}, 0.0, {{{5, 2.0}, 0.3}}, nullptr).status,
            DetourStatus::kClear);  // 1.7 m off the path
  EXPECT_EQ(plan_detour(ref, {4, 0, 0}, 4.0, {{{9.9, 0.0}, 0.3}}, nullptr, {}).status,
            DetourStatus::kBlocked);  // on the goal: nothing to re-join
  DetourConfig near;
  near.lookahead = 3.0;
  EXPECT_FALSE(blocked_stretch(ref, 0.0, {{{5, 0}, 0.3}}, near));  // beyond the lookahead
}

TEST(Detour, GoesAroundAndRejoins) {
  const ClothoidSpline ref = straight(12);
  const Circle o{{5.0, 0.1}, 0.3};  // a person standing just left of the path
  const DetourConfig cfg;
  const Detour d = plan_detour(ref, {0.5, 0.0, 0.0}, 0.5, {o}, nullptr, cfg);
  ASSERT_EQ(d.status, DetourStatus::kDetour);
  ASSERT_TRUE(d.path);
  EXPECT_EQ(d.side, -1);  // away from the centre: on the right
  EXPECT_NEAR(d.blocked_from, 5.0 - std::sqrt(0.7 * 0.7 - 0.1 * 0.1), 0.06);
  // Clear of the obstacle by min_clearance everywhere.
  EXPECT_GE(min_edge_distance(*d.path, o), cfg.min_clearance - 1e-9);
  // Starts at the walker with its heading, ends at the goal with the reference's heading.
  const CurveState start = d.path->at(0), end = d.path->at(d.path->length());
  EXPECT_NEAR(start.x, 0.5, 1e-9);
  EXPECT_NEAR(start.y, 0.0, 1e-9);
  EXPECT_NEAR(start.theta, 0.0, 1e-9);
  EXPECT_NEAR(end.x, 12.0, 1e-6);
  EXPECT_NEAR(end.y, 0.0, 1e-6);
  EXPECT_NEAR(std::remainder(end.theta, 2 * M_PI), 0.0, 1e-6);
  // Re-joined: from the rejoin point on, the new path lies on the reference.
  EXPECT_NEAR(d.rejoin_s, d.blocked_to + cfg.rejoin, 1e-9);
  for (const CurveState& c : d.path->sample(0.05)) {
    if (c.x >= d.rejoin_s + 1e-6) {
      EXPECT_NEAR(c.y, 0.0, 1e-6) << c.x;
    }
  }
  // And it went round on the right.
  double lowest = 0;
  for (const CurveState& c : d.path->sample(0.05)) lowest = std::min(lowest, c.y);
  EXPECT_LT(lowest, -(0.3 + cfg.min_clearance - 0.1));
}

TEST(Detour, TwoCloseObstaclesAreOneStretch) {
  const ClothoidSpline ref = straight(14);
  const std::vector<Circle> obstacles{{{5.0, -0.1}, 0.25}, {{6.0, 0.1}, 0.25}};
  const auto stretch = blocked_stretch(ref, 0.0, obstacles, {});
  ASSERT_TRUE(stretch);
  EXPECT_GT(stretch->second, 6.0);
  const Detour d = plan_detour(ref, {0, 0, 0}, 0.0, obstacles, nullptr);
  ASSERT_EQ(d.status, DetourStatus::kDetour);
  for (const Circle& o : obstacles) EXPECT_GE(min_edge_distance(*d.path, o), 0.4 - 1e-9);
}

TEST(Detour, TheMapDecidesTheSide) {
  // A corridor 4 m wide (y in [−2, 2]) whose right half is walled off near the obstacle:
  // the detour must pass on the left even though the obstacle leans left.
  MapGeometry g{300, 80, 0.05, {-1.0, -2.0, 0.0}};
  std::vector<CellState> cells(300 * 80, CellState::kFree);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 300; ++x) {
      const double px = -1.0 + (x + 0.5) * 0.05, py = -2.0 + (y + 0.5) * 0.05;
      const bool border = x == 0 || y == 0 || x == 299 || y == 79;
      const bool wall = px > 3.0 && px < 8.0 && py < -0.45;
      if (border || wall) cells[static_cast<std::size_t>(y * 300 + x)] = CellState::kOccupied;
    }
  const OccupancyMap map(g, cells);
  const ClothoidSpline ref = straight(12);
  const Circle o{{5.5, 0.05}, 0.3};
  const Detour d = plan_detour(ref, {0, 0, 0}, 0.0, {o}, &map);
  ASSERT_EQ(d.status, DetourStatus::kDetour);
  EXPECT_EQ(d.side, 1);
  for (const CurveState& c : d.path->sample(0.05)) ASSERT_TRUE(map.free_at({c.x, c.y}));
  // With the left blocked too, there is no way round.
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 300; ++x) {
      const double px = -1.0 + (x + 0.5) * 0.05, py = -2.0 + (y + 0.5) * 0.05;
      if (px > 3.0 && px < 8.0 && py > 0.55)
        cells[static_cast<std::size_t>(y * 300 + x)] = CellState::kOccupied;
    }
  const OccupancyMap closed(g, cells);
  EXPECT_EQ(plan_detour(ref, {0, 0, 0}, 0.0, {o}, &closed).status, DetourStatus::kBlocked);
}

TEST(Detour, StairsInThePriorsAreAvoidedLikeDangerousCells) {
  const ClothoidSpline ref = straight(12);
  const Circle o{{5.0, 0.1}, 0.3};  // leans left: the right would be the first choice
  SemanticPriors priors;
  priors.origin = {0, -3};
  priors.width = 12;
  priors.height = 6;
  priors.stairs.assign(72, 0);
  for (int ix = 3; ix < 8; ++ix)
    priors.stairs[static_cast<std::size_t>(2 * 12 + ix)] = 1;  // y ∈ [−1, 0)
  const Detour d = plan_detour(ref, {0, 0, 0}, 0.0, {o}, nullptr, {}, &priors);
  ASSERT_EQ(d.status, DetourStatus::kDetour);
  EXPECT_EQ(d.side, 1);
  for (const CurveState& c : d.path->sample(0.05)) ASSERT_FALSE(priors.stairs_at({c.x, c.y}));
  EXPECT_EQ(plan_detour(ref, {0, 0, 0}, 0.0, {o}, nullptr).side, -1);  // without the priors
}

TEST(Detour, TailContinuesTheHeadingItIsGiven) {
  const ClothoidSpline arc({Clothoid({0, 0, 0}, 0.5, 0.0, 3.0)});
  const std::vector<Clothoid> tail = spline_tail(arc, 1.0, 0.5 + 2 * M_PI);
  ASSERT_EQ(tail.size(), 1u);
  EXPECT_NEAR(tail[0].start().theta, 0.5 + 2 * M_PI, 1e-12);
  EXPECT_NEAR(tail[0].length(), 2.0, 1e-12);
  EXPECT_NEAR(tail[0].end().x, arc.at(3.0).x, 1e-9);
  EXPECT_THROW(spline_tail(arc, 3.0, 0.0), harc::InvalidArgument);
}

TEST(Detour, BadObstaclesAreRefused) {
  const ClothoidSpline ref = straight(10);
  EXPECT_THROW(blocked_stretch(ref, 0, {{{std::nan(""), 0}, 0.3}}), harc::InvalidArgument);
  EXPECT_THROW(blocked_stretch(ref, 0, {{{1, 0}, -0.3}}), harc::InvalidArgument);
  EXPECT_THROW(blocked_stretch(ref, 0, std::vector<Circle>(kMaxObstacles + 1)),
               harc::InvalidArgument);
}

}  // namespace
