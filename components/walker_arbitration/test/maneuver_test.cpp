// maneuver.hpp: Eq. 4.2–4.3 features, segments sampled from curves and from tracks, the grid.
#include "harc/walker_arbitration/maneuver.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>
#include <limits>

using namespace harc::walker_arbitration;

namespace {

constexpr std::size_t at(int channel, int sample) {
  return static_cast<std::size_t>(channel * kSegmentSamples + sample);
}

/// Poses every `step` m along a circle of radius r (counter-clockwise), heading wrapped,
/// starting at heading theta0, ending after `length` m.
std::vector<Pose2> circle_track(double r, double theta0, double length, double step) {
  std::vector<Pose2> track;
  for (double s = 0.0; s <= length + 1e-12; s += step) {
    const double th = theta0 + s / r;
    // Centre at the origin: the position is r·(sin th, −cos th) for a left turn.
    track.push_back({r * std::sin(th), -r * std::cos(th), wrap_angle(th)});
  }
  return track;
}

}  // namespace

TEST(SegmentFeatures, AreChannelMajorOffsetsAndTrigOfAHandMadeSegment) {
  Segment seg{};
  for (int i = 0; i < kSegmentSamples; ++i)
    seg[static_cast<std::size_t>(i)] = {3.0 + 0.1 * i, -2.0 + 0.05 * i, 0.2 * i, 0.01 * i};
  const SegmentFeatures f = segment_features(seg);
  for (int i = 0; i < kSegmentSamples; ++i) {
    EXPECT_NEAR(f[at(0, i)], 0.1 * i, 1e-6) << i;
    EXPECT_NEAR(f[at(1, i)], 0.05 * i, 1e-6) << i;
    EXPECT_NEAR(f[at(2, i)], std::cos(0.2 * i), 1e-6) << i;
    EXPECT_NEAR(f[at(3, i)], std::sin(0.2 * i), 1e-6) << i;
    EXPECT_NEAR(f[at(4, i)], 0.01 * i, 1e-7) << i;
  }
  EXPECT_EQ(f[at(0, 0)], 0.0f);
  EXPECT_EQ(f[at(1, 0)], 0.0f);
}

TEST(SegmentFeatures, RejectNonFiniteSamples) {
  Segment seg{};
  seg[5].kappa = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(segment_features(seg), harc::InvalidArgument);
  seg[5].kappa = 0.0;
  seg[7].x = std::numeric_limits<double>::infinity();
  EXPECT_THROW(segment_features(seg), harc::InvalidArgument);
}

TEST(SampleSegment, TakesTwelveSamplesEveryTenCentimetresAndRefusesWhatDoesNotFit) {
  const ClothoidSpline line({Clothoid({1.0, 2.0, 0.5}, 0.0, 0.0, 2.0)});
  const auto seg = sample_segment(line, 0.3);
  ASSERT_TRUE(seg);
  for (int i = 0; i < kSegmentSamples; ++i) {
    const double s = 0.3 + 0.1 * i;
    EXPECT_NEAR((*seg)[static_cast<std::size_t>(i)].x, 1.0 + s * std::cos(0.5), 1e-12);
    EXPECT_NEAR((*seg)[static_cast<std::size_t>(i)].y, 2.0 + s * std::sin(0.5), 1e-12);
    EXPECT_NEAR((*seg)[static_cast<std::size_t>(i)].theta, 0.5, 1e-12);
  }
  EXPECT_TRUE(sample_segment(line, 2.0 - kSegmentLength));  // ends exactly at the end
  EXPECT_FALSE(sample_segment(line, 2.0 - kSegmentLength + 1e-6));
  EXPECT_FALSE(sample_segment(line, -0.01));
}

TEST(SegmentFromTrack, AStraightTrackHasZeroCurvature) {
  std::vector<Pose2> track;
  for (int k = 0; k <= 100; ++k)
    track.push_back({0.03 * k * std::cos(0.7), 0.03 * k * std::sin(0.7), 0.7});
  const auto seg = segment_from_track(track);
  ASSERT_TRUE(seg);
  const Pose2& last = track.back();
  for (int i = 0; i < kSegmentSamples; ++i) {
    const SegmentSample& s = (*seg)[static_cast<std::size_t>(i)];
    const double back = (kSegmentSamples - 1 - i) * kSegmentStep;
    EXPECT_NEAR(s.x, last.x - back * std::cos(0.7), 1e-9) << i;
    EXPECT_NEAR(s.y, last.y - back * std::sin(0.7), 1e-9) << i;
    EXPECT_NEAR(s.theta, 0.7, 1e-12) << i;
    EXPECT_NEAR(s.kappa, 0.0, 1e-9) << i;
  }
}

TEST(SegmentFromTrack, ACircularTrackHasCurvatureOneOverR) {
  const double r = 2.0;
  const auto seg = segment_from_track(circle_track(r, 0.3, 3.0, 0.02));
  ASSERT_TRUE(seg);
  // Travelled distance is summed over chords, shorter than the arc by (step/r)²/24 (4e-6 here
  // for 2 cm steps on r = 2 m): heading per metre comes out that much higher.
  for (const SegmentSample& s : *seg) {
    EXPECT_NEAR(s.kappa, 1.0 / r, 1e-5);
    EXPECT_NEAR(std::hypot(s.x, s.y), r, 1e-3);  // chords of 2 cm: within 25 µm of the arc
  }
  // The segment's samples are 0.1 m of arc apart: 0.05 rad of heading.
  EXPECT_NEAR((*seg)[11].theta - (*seg)[0].theta, kSegmentLength / r, 1e-5);
}

TEST(SegmentFromTrack, CrossesTheHeadingSeamAtPlusMinusPi) {
  // Heading runs from 2.6 rad up through π (wrapped to −π) to about −2.6: the wrapped track
  // jumps by −2π, the segment's heading must not.
  const double r = 1.5;
  const std::vector<Pose2> track = circle_track(r, 2.6, 1.5, 0.01);
  bool jumps = false;
  for (std::size_t k = 1; k < track.size(); ++k)
    jumps = jumps || track[k].theta < track[k - 1].theta;
  ASSERT_TRUE(jumps) << "the test track must cross the seam";
  const auto seg = segment_from_track(track);
  ASSERT_TRUE(seg);
  for (int i = 1; i < kSegmentSamples; ++i)
    EXPECT_NEAR(
        (*seg)[static_cast<std::size_t>(i)].theta - (*seg)[static_cast<std::size_t>(i - 1)].theta,
        kSegmentStep / r, 1e-6)
        << i;
  for (const SegmentSample& s : *seg) EXPECT_NEAR(s.kappa, 1.0 / r, 1e-5);  // chords, as above
  // The newest sample keeps the newest pose's (wrapped) heading.
  EXPECT_NEAR((*seg)[11].theta, track.back().theta, 1e-12);
}

TEST(SegmentFromTrack, NeedsElevenTenthsOfAMetre) {
  std::vector<Pose2> track;
  for (int k = 0; k <= 10; ++k) track.push_back({0.1 * k, 0.0, 0.0});  // 1.0 m
  EXPECT_FALSE(segment_from_track(track));
  track.push_back({1.1, 0.0, 0.0});
  EXPECT_TRUE(segment_from_track(track));
  EXPECT_FALSE(segment_from_track({}));
  EXPECT_FALSE(segment_from_track({{0, 0, 0}}));
}

TEST(SegmentFromTrack, StandingStillDoesNotCount) {
  std::vector<Pose2> track;
  for (int k = 0; k <= 20; ++k) track.push_back({0.1 * k, 0.0, 0.0});
  for (int k = 0; k < 50; ++k) track.push_back(track.back());  // the walker stopped
  const auto seg = segment_from_track(track);
  ASSERT_TRUE(seg);
  EXPECT_NEAR((*seg)[0].x, 2.0 - kSegmentLength, 1e-9);
  EXPECT_NEAR((*seg)[11].x, 2.0, 1e-9);
}

TEST(BehaviourGrid, AtFindsTheCellOfAPointAndNothingOutside) {
  BehaviourGrid g;
  g.origin = {-1.0, 2.0};
  g.width = 3, g.height = 2;
  g.cells.assign(6, {});
  g.cells[1 * 3 + 2].push_back({Maneuver::kLeft, 0.5});
  const auto* cell = g.at({1.5, 3.2});  // ix 2, iy 1
  ASSERT_NE(cell, nullptr);
  ASSERT_EQ(cell->size(), 1u);
  EXPECT_EQ((*cell)[0].maneuver, Maneuver::kLeft);
  EXPECT_NE(g.at({-1.0, 2.0}), nullptr);
  EXPECT_EQ(g.at({-1.01, 2.5}), nullptr);
  EXPECT_EQ(g.at({2.0, 2.5}), nullptr);
  EXPECT_EQ(g.at({0.0, 4.0}), nullptr);
}
