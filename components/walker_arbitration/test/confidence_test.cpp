// The neighbourhood confidence and the low-pass on ε (confidence.hpp), on hand-made cells.
#include "harc/walker_arbitration/confidence.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>
#include <limits>
#include <random>

using namespace harc::walker_arbitration;

namespace {

/// 3 × 3 cells of 1 m from the origin; the centre (1, 1) and its right neighbour (2, 1) hold
/// entries, the rest are empty.
BehaviourGrid hand_grid() {
  BehaviourGrid g;
  g.width = 3;
  g.height = 3;
  g.cells.resize(9);
  g.cells[4] = {{Maneuver::kStraight, 0.0}, {Maneuver::kLeft, M_PI / 2}};  // (1, 1)
  g.cells[5] = {{Maneuver::kRight, 0.3}};                                  // (2, 1)
  return g;
}

TEST(Confidence, NormalManeuversAreThoseOfTheNeighbourhoodInTheUsersDirection) {
  const BehaviourGrid g = hand_grid();
  // Heading east in the centre cell: straight (0 rad) and, from the neighbour, right (0.3 rad);
  // the left turn heads north, 90° off.
  auto n = normal_maneuvers(&g, {1.5, 1.5}, 0.0, {});
  ASSERT_TRUE(n);
  EXPECT_FALSE((*n)[0]);
  EXPECT_TRUE((*n)[1]);
  EXPECT_TRUE((*n)[2]);
  // Radius 0: the centre cell alone, the neighbour's right turn is not seen.
  n = normal_maneuvers(&g, {1.5, 1.5}, 0.0, {0, M_PI / 4});
  ASSERT_TRUE(n);
  EXPECT_FALSE((*n)[1]);
  EXPECT_TRUE((*n)[2]);
  // Heading north: only the left turn.
  n = normal_maneuvers(&g, {1.5, 1.5}, M_PI / 2, {});
  ASSERT_TRUE(n);
  EXPECT_TRUE((*n)[0]);
  EXPECT_FALSE((*n)[1]);
  EXPECT_FALSE((*n)[2]);
  // Heading west: entries around, none this way — nothing is normal.
  n = normal_maneuvers(&g, {1.5, 1.5}, M_PI, {});
  ASSERT_TRUE(n);
  EXPECT_FALSE((*n)[0] || (*n)[1] || (*n)[2]);
  // Across ±π: an entry at 3 rad is 0.28 rad from −3 rad.
  BehaviourGrid wrap = hand_grid();
  wrap.cells[4] = {{Maneuver::kLeft, 3.0}};
  n = normal_maneuvers(&wrap, {1.5, 1.5}, -3.0, {0, M_PI / 4});
  ASSERT_TRUE(n);
  EXPECT_TRUE((*n)[0]);
}

TEST(Confidence, NoAnswerWithoutEntriesNearby) {
  const BehaviourGrid g = hand_grid();
  EXPECT_FALSE(normal_maneuvers(nullptr, {1.5, 1.5}, 0.0, {}));
  EXPECT_FALSE(normal_maneuvers(&g, {-0.5, 1.5}, 0.0, {}));  // outside the grid
  EXPECT_FALSE(normal_maneuvers(&g, {3.5, 1.5}, 0.0, {}));
  BehaviourGrid empty = hand_grid();
  empty.cells.assign(9, {});
  EXPECT_FALSE(normal_maneuvers(&empty, {1.5, 1.5}, 0.0, {}));
  // A corner cell (0, 0) sees the centre within radius 1, but not within 0.
  EXPECT_TRUE(normal_maneuvers(&g, {0.5, 0.5}, 0.0, {}));
  EXPECT_FALSE(normal_maneuvers(&g, {0.5, 0.5}, 0.0, {0, M_PI / 4}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(normal_maneuvers(&g, {nan, 1.5}, 0.0, {}));
  EXPECT_FALSE(normal_maneuvers(&g, {1.5, 1.5}, nan, {}));
  EXPECT_THROW(normal_maneuvers(&g, {1.5, 1.5}, 0.0, {-1, 0.5}), harc::InvalidArgument);
  EXPECT_THROW(normal_maneuvers(&g, {1.5, 1.5}, 0.0, {1, -0.5}), harc::InvalidArgument);
}

TEST(Confidence, IndexAnswersExactlyAsTheScan) {
  // Random grids (some cells empty, up to 40 entries, headings anywhere incl. ±π) and random
  // queries, inside and outside, for radius 0..2 and two bounds.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-4.0, 4.0), pos(-1.0, 9.0);
  for (int trial = 0; trial < 6; ++trial) {
    BehaviourGrid g;
    g.origin = {-0.5, 0.25};
    g.cell_size = 0.9;
    g.width = 8;
    g.height = 7;
    g.cells.resize(56);
    for (auto& cell : g.cells) {
      const int n = static_cast<int>(rng() % 41) - 10;  // ≤ 0: empty
      for (int i = 0; i < n; ++i)
        cell.push_back({static_cast<Maneuver>(rng() % 3), i == 0 ? M_PI : angle(rng)});
    }
    const NeighbourhoodConfig config{trial % 3, trial < 3 ? M_PI / 4 : 0.2};
    const NeighbourhoodIndex index(g, config);
    for (int q = 0; q < 2000; ++q) {
      const Point2 p{pos(rng), pos(rng)};
      const double heading = q % 50 == 0 ? -M_PI : angle(rng);
      const auto scan = normal_maneuvers(&g, p, heading, config);
      const auto fast = index.normal_maneuvers(p, heading);
      ASSERT_EQ(scan.has_value(), fast.has_value()) << trial << " " << q;
      if (scan) {
        ASSERT_EQ(*scan, *fast) << trial << " " << q;
      }
    }
  }
  const NeighbourhoodIndex hand(hand_grid(), {});
  EXPECT_EQ(*hand.normal_maneuvers({1.5, 1.5}, 0.0), (std::array<bool, 3>{false, true, true}));
  EXPECT_THROW(NeighbourhoodIndex(hand_grid(), {-1, 0.5}), harc::InvalidArgument);
}

TEST(Confidence, EpsilonSumsTheNormalClasses) {
  const std::array<double, 3> p{0.6, 0.1, 0.3};
  EXPECT_NEAR(normal_confidence({true, false, true}, p), 0.9, 1e-12);
  EXPECT_NEAR(normal_confidence({false, true, false}, p), 0.1, 1e-12);
  EXPECT_EQ(normal_confidence({false, false, false}, p), 0.0);
  EXPECT_NEAR(normal_confidence({true, true, true}, p), 1.0, 1e-12);
  EXPECT_EQ(normal_confidence({true, true, true}, {0.6, 0.6, 0.6}), 1.0);  // clamped
  EXPECT_EQ(
      normal_confidence({true, false, false}, {std::numeric_limits<double>::quiet_NaN(), 0.5, 0.5}),
      0.0);
}

TEST(Confidence, FilterIsAFirstOrderLowPass) {
  ConfidenceFilter f(0.5);
  EXPECT_EQ(f.value(), 1.0);
  // One step of 0.1 s towards 0: 1 − (1 − e^(−0.2)) = e^(−0.2).
  EXPECT_NEAR(f.update(0.0, 0.1), std::exp(-0.2), 1e-12);
  // A whole time constant in 50 steps of 10 ms: e^(−0.2) e^(−1).
  for (int i = 0; i < 50; ++i) f.update(0.0, 0.01);
  EXPECT_NEAR(f.value(), std::exp(-1.2), 1e-12);
  // Δt ≤ 0 (a repeated stamp) and non-finite inputs move nothing.
  const double v = f.value();
  EXPECT_EQ(f.update(1.0, 0.0), v);
  EXPECT_EQ(f.update(std::numeric_limits<double>::quiet_NaN(), 0.01), v);
  EXPECT_EQ(f.update(1.0, std::numeric_limits<double>::infinity()), v);
  // Inputs outside [0, 1] are clamped; T = 0 passes ε through.
  ConfidenceFilter pass(0.0);
  EXPECT_EQ(pass.update(0.25, 0.01), 0.25);
  EXPECT_EQ(pass.update(7.0, 0.01), 1.0);
  pass.reset(0.4);
  EXPECT_EQ(pass.value(), 0.4);
  EXPECT_THROW(ConfidenceFilter(-1.0), harc::InvalidArgument);
  EXPECT_THROW(ConfidenceFilter(std::numeric_limits<double>::infinity()), harc::InvalidArgument);
}

}  // namespace
