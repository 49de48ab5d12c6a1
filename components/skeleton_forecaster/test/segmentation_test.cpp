#include "harc/skeleton/segmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "harc/skeleton/error.hpp"

using namespace harc::skeleton;

// Reach, pause, transport, pause, return: three movements at 30 fps. Boundaries must fall
// inside the two pauses, and nowhere else.
TEST(Segmentation, CutsAtThePausesBetweenMovements) {
  std::vector<Pose> poses;
  auto min_jerk = [](double s) { return s * s * s * (10 - 15 * s + 6 * s * s); };
  const Eigen::RowVector3d p[] = {
      {0.2, 0.1, 0.8}, {0.5, 0.5, 0.8}, {-0.1, 0.5, 0.9}, {0.2, 0.1, 0.8}};
  std::vector<std::pair<int, int>> pauses;
  for (int m = 0; m < 3; ++m) {
    for (int t = 0; t < 30; ++t) {
      Pose q = Pose::Zero();
      q.row(kWristR) = p[m] + (p[m + 1] - p[m]) * min_jerk(t / 29.0);
      q.row(kWristL) << -0.2, 0.1, 0.8;
      poses.push_back(q);
    }
    if (m < 2) {
      const int b = static_cast<int>(poses.size());
      for (int t = 0; t < 10; ++t) poses.push_back(poses.back());
      pauses.emplace_back(b - 3, b + 13);
    }
  }
  const auto segs = segment_by_hand_speed(poses, 30.0);
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_EQ(segs.front().begin, 0);
  EXPECT_EQ(segs.back().end, static_cast<int>(poses.size()));
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    EXPECT_EQ(segs[i].end, segs[i + 1].begin);
    EXPECT_GE(segs[i].end, pauses[i].first) << "boundary " << i;
    EXPECT_LE(segs[i].end, pauses[i].second) << "boundary " << i;
  }
}

TEST(Segmentation, AStillPersonIsOneSegment) {
  std::vector<Pose> poses(90, Pose::Constant(0.3));
  const auto segs = segment_by_hand_speed(poses, 30.0);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].end, 90);
}

TEST(Segmentation, RejectsNonFinitePoses) {
  std::vector<Pose> poses(10, Pose::Zero());
  poses[4](kWristL, 1) = std::nan("");
  EXPECT_THROW(segment_by_hand_speed(poses, 30.0), SkeletonError);
  EXPECT_THROW(segment_by_hand_speed(poses, 0.0), SkeletonError);
}

// A hand-made speed profile: a 1 s reach (bell, peak 0.6 m/s), a 1.2 s pause in which the hand
// wobbles (0.07 ± 0.05 m/s, period 0.4 s: below rearm_speed, crossing pause_speed), a 1 s
// transport. With hysteresis the pause gives one boundary; without it, one per wobble.
TEST(Segmentation, HysteresisGivesOneBoundaryPerJitteringPause) {
  constexpr double kPi = 3.14159265358979;
  std::vector<double> speed;
  for (int t = 0; t < 30; ++t) speed.push_back(0.6 * std::pow(std::sin(kPi * (t + 0.5) / 30), 2));
  for (int t = 0; t < 36; ++t) speed.push_back(0.07 + 0.05 * std::sin(2 * kPi * t / 12.0));
  for (int t = 0; t < 30; ++t) speed.push_back(0.6 * std::pow(std::sin(kPi * (t + 0.5) / 30), 2));
  std::vector<Pose> poses;
  double x = 0;
  for (double v : speed) {
    Pose q = Pose::Zero();
    x += v / 30.0;
    q.row(kWristR) << x, 0.3, 0.9;
    q.row(kWristL) << -0.2, 0.1, 0.8;
    poses.push_back(q);
  }
  const auto segs = segment_by_hand_speed(poses, 30.0);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_GE(segs[0].end, 26);  // where the reach has slowed to the pause
  EXPECT_LT(segs[0].end, 66);
  SegmentationConfig no_hysteresis;
  no_hysteresis.rearm_speed = no_hysteresis.pause_speed;
  EXPECT_GE(segment_by_hand_speed(poses, 30.0, no_hysteresis).size(), 4u);
  SegmentationConfig bad;
  bad.rearm_speed = 0.5 * bad.pause_speed;
  EXPECT_THROW(segment_by_hand_speed(poses, 30.0, bad), SkeletonError);
}
