#include "harc/walker_arbitration/reference_tracking.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control_test_support.hpp"

using namespace harc::walker_arbitration;
using harc::walker_arbitration::testing::FakeClassifier;

namespace {

ClothoidSpline straight(double length) {
  return ClothoidSpline({Clothoid({0, 0, 0}, 0.0, 0.0, length)});
}

TEST(Projection, StraightLine) {
  const Projection p = project(straight(10), {3.0, 0.5}, -1.0);
  EXPECT_NEAR(p.state.s, 3.0, 1e-9);
  EXPECT_NEAR(p.state.theta, 0.0, 1e-12);
  EXPECT_NEAR(p.lateral, 0.5, 1e-9);  // left of the path
  EXPECT_NEAR(p.distance, 0.5, 1e-9);
  EXPECT_NEAR(project(straight(10), {4.2, -0.3}, 3.0).lateral, -0.3, 1e-9);
}

TEST(Projection, CircleArcByHand) {
  // A left circle of radius 2 from the origin heading +x: centre (0, 2). The point at angle
  // φ from the start, radius 2.5 from the centre, projects to s = 2φ, outside (right): −0.5.
  const ClothoidSpline arc({Clothoid({0, 0, 0}, 0.5, 0.0, 2.0 * M_PI)});
  const double phi = 1.1;
  const Point2 p{2.5 * std::sin(phi), 2.0 - 2.5 * std::cos(phi)};
  const Projection q = project(arc, p, -1.0);
  EXPECT_NEAR(q.state.s, 2.0 * phi, 1e-8);
  EXPECT_NEAR(q.state.theta, phi, 1e-8);
  EXPECT_NEAR(q.state.kappa, 0.5, 1e-12);
  EXPECT_NEAR(q.lateral, -0.5, 1e-8);
}

TEST(Projection, TheWindowKeepsToTheNearBranch) {
  // A U-turn: out along y = 0, back along y = 1.2 (a circle of radius 0.6). The point
  // (1, 0.65) is nearer the way back (0.55) than the way out (0.65); with the hint on the way
  // out it stays there.
  const ClothoidSpline u({Clothoid({0, 0, 0}, 0.0, 0.0, 4.0),
                          Clothoid({4, 0, 0}, 1 / 0.6, 0, M_PI * 0.6),
                          Clothoid({4, 1.2, M_PI}, 0.0, 0.0, 4.0)});
  EXPECT_NEAR(project(u, {1.0, 0.65}, -1.0).state.theta, M_PI, 1e-6);  // global: the way back
  const Projection p = project(u, {1.0, 0.65}, 0.9);
  EXPECT_NEAR(p.state.s, 1.0, 1e-9);
  EXPECT_NEAR(p.lateral, 0.65, 1e-9);
}

TEST(Projection, LeavingTheWindowSearchesTheWholeCurve) {
  // A hint at s = 1 but the walker at x = 7 (a pose fix moved it): not stuck at the window's
  // edge (s = 3), found at s = 7.
  const Projection p = project(straight(10), {7.0, 0.2}, 1.0);
  EXPECT_NEAR(p.state.s, 7.0, 1e-9);
  EXPECT_NEAR(p.lateral, 0.2, 1e-9);
}

TEST(ReferenceClass, TheEntryWhoseHeadingMatchesWins) {
  BehaviourGrid grid;
  grid.width = 10;
  grid.height = 2;
  grid.cells.resize(20);
  grid.cells[3] = {{Maneuver::kLeft, M_PI}, {Maneuver::kRight, 0.1}, {Maneuver::kStraight, 1.5}};
  FakeClassifier classifier;
  const ClothoidSpline line = straight(10);
  const Projection p = project(line, {3.5, 0.5}, -1.0);
  const ReferenceClass c = reference_class(&grid, {3.5, 0.5}, line, p, classifier);
  EXPECT_TRUE(c.valid);
  EXPECT_TRUE(c.from_grid);
  EXPECT_EQ(c.maneuver, Maneuver::kRight);
  EXPECT_DOUBLE_EQ(c.heading, 0.1);
  EXPECT_EQ(classifier.calls, 0);
}

TEST(ReferenceClass, EmptyCellOrNoMatchFallsBackToThePathsOwnSegment) {
  BehaviourGrid grid;
  grid.width = 10;
  grid.height = 2;
  grid.cells.resize(20);
  grid.cells[3] = {{Maneuver::kLeft, M_PI}};  // people cross it the other way only
  FakeClassifier classifier;
  // A path that turns left by 1 rad over its first metre, then goes straight.
  const ClothoidSpline path({Clothoid({0, 0, 0}, 1.0, 0.0, 1.0),
                             Clothoid({std::sin(1.0), 1 - std::cos(1.0), 1.0}, 0, 0, 5.0)});
  const Projection at_start = project(path, {0.0, 0.0}, -1.0);
  const ReferenceClass a = reference_class(&grid, {0.0, 0.0}, path, at_start, classifier);
  EXPECT_TRUE(a.valid);
  EXPECT_FALSE(a.from_grid);
  EXPECT_EQ(a.maneuver, Maneuver::kLeft);  // classified from the path's own segment
  EXPECT_EQ(classifier.calls, 1);
  const Projection later = project(path, {3.2, 0.3}, -1.0);
  const ReferenceClass b = reference_class(&grid, {3.2, 0.3}, path, later, classifier);
  EXPECT_FALSE(b.from_grid);  // the cell's only entry is π away
  EXPECT_EQ(b.maneuver, Maneuver::kStraight);
  // No grid at all, and a path too short for a segment: no class.
  EXPECT_FALSE(reference_class(nullptr, {0, 0}, straight(0.5), project(straight(0.5), {0, 0}, -1.0),
                               classifier)
                   .valid);
}

}  // namespace
