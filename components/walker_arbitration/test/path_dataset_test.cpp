// path_dataset.hpp: labels of hand-made curves, segment cutting, balancing, path generation.
#include "harc/walker_arbitration/path_dataset.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>

#include "test_maps.hpp"

using namespace harc::walker_arbitration;

namespace {

Segment arc_segment(double kappa, double theta0 = 2.0) {
  const ClothoidSpline arc({Clothoid({1.0, 1.0, theta0}, kappa, 0.0, 2.0)});
  return *sample_segment(arc, 0.0);
}

}  // namespace

TEST(LabelSegment, LabelsHandMadeArcsByTheirHeadingChange) {
  // Over 1.1 m a curvature κ turns the heading by 1.1 κ.
  EXPECT_EQ(label_segment(arc_segment(0.5)), Maneuver::kLeft);    // +0.55 rad
  EXPECT_EQ(label_segment(arc_segment(-0.5)), Maneuver::kRight);  // −0.55 rad
  EXPECT_EQ(label_segment(arc_segment(0.0)), Maneuver::kStraight);
  EXPECT_EQ(label_segment(arc_segment(0.1)), Maneuver::kStraight);    // +0.11 rad
  EXPECT_EQ(label_segment(arc_segment(-0.15)), Maneuver::kStraight);  // −0.165 rad
  EXPECT_EQ(label_segment(arc_segment(0.2)), Maneuver::kLeft);        // +0.22 rad
  EXPECT_EQ(label_segment(arc_segment(-0.2)), Maneuver::kRight);
  // The label does not depend on the heading: across the ±π seam too.
  EXPECT_EQ(label_segment(arc_segment(0.5, M_PI - 0.2)), Maneuver::kLeft);
  EXPECT_EQ(label_segment(arc_segment(-0.5, -M_PI + 0.2)), Maneuver::kRight);
  EXPECT_EQ(label_segment(arc_segment(0.5), 0.6), Maneuver::kStraight);  // threshold honoured
  EXPECT_THROW(label_segment(arc_segment(0.5), 0.0), harc::InvalidArgument);
}

TEST(CurveSegments, CutsEveryStrideUntilTheCurveEnds) {
  const ClothoidSpline arc({Clothoid({0, 0, 0}, 0.5, 0.0, 3.0)});
  const auto segs = curve_segments(arc, 0.25);
  // Starts 0, 0.25, …, ≤ 3.0 − 1.1 = 1.9: 8 segments.
  ASSERT_EQ(segs.size(), 8u);
  for (const auto& s : segs) {
    EXPECT_EQ(s.label, Maneuver::kLeft);
    EXPECT_NEAR(s.heading_change, 0.55, 1e-9);
  }
  EXPECT_THROW(curve_segments(arc, 0.0), harc::InvalidArgument);
}

TEST(BalanceSegments, KeepsAsManyOfEachClassAsTheRarestHasAndIsSeeded) {
  std::vector<LabelledSegment> in;
  for (int i = 0; i < 50; ++i) in.push_back({{}, Maneuver::kStraight, 0.01 * i});
  for (int i = 0; i < 7; ++i) in.push_back({{}, Maneuver::kLeft, 1.0 + i});
  for (int i = 0; i < 12; ++i) in.push_back({{}, Maneuver::kRight, -1.0 - i});
  const auto out = balance_segments(in, 3);
  ASSERT_EQ(out.size(), 21u);
  int count[3] = {0, 0, 0};
  for (const auto& s : out) ++count[static_cast<int>(s.label)];
  EXPECT_EQ(count[0], 7);
  EXPECT_EQ(count[1], 7);
  EXPECT_EQ(count[2], 7);
  const auto again = balance_segments(in, 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(out[i].heading_change, again[i].heading_change);
  const auto other = balance_segments(in, 4);
  bool differs = false;
  for (std::size_t i = 0; i < out.size(); ++i)
    differs = differs || out[i].heading_change != other[i].heading_change;
  EXPECT_TRUE(differs);
}

TEST(GeneratePaths, FillsEachClassQuotaWithClearPlannedPaths) {
  // A room with a pillar block: paths go straight, or bend left or right round it.
  const OccupancyMap map = harc::walker_arbitration::test::room(8.0, 8.0, {{3.0, 3.0, 5.0, 5.0}});
  const Roadmap rm = build_roadmap(map);
  PathSetOptions o;
  o.paths = 30;
  o.seed = 5;
  const PathSet set = generate_paths(rm, map, o);
  ASSERT_EQ(set.paths.size(), 30u);
  EXPECT_EQ(set.paths_per_class[0], 10);
  EXPECT_EQ(set.paths_per_class[1], 10);
  EXPECT_EQ(set.paths_per_class[2], 10);
  for (const GeneratedPath& p : set.paths) {
    double extreme = 0.0;
    for (const auto& s : curve_segments(p.curve, o.segment_stride))
      if (std::abs(s.heading_change) > std::abs(extreme)) extreme = s.heading_change;
    EXPECT_EQ(p.path_class, extreme > o.turn_threshold    ? Maneuver::kLeft
                            : extreme < -o.turn_threshold ? Maneuver::kRight
                                                          : Maneuver::kStraight);
    for (const CurveState& c : p.curve.sample(0.05)) ASSERT_TRUE(map.free_at({c.x, c.y}));
  }
  const PathSet again = generate_paths(rm, map, o);
  ASSERT_EQ(again.paths.size(), set.paths.size());
  for (std::size_t i = 0; i < set.paths.size(); ++i)
    EXPECT_EQ(again.paths[i].curve.length(), set.paths[i].curve.length());
}
