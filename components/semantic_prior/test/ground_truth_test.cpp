#include "harc/semantic_prior/ground_truth.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>

using namespace harc::semantic_prior;

namespace {

/// An agent walking along row 5 (y = 2.2 m at 0.4 m cells) from x = 0.2 m to the right at
/// 1 m/s, sampled at 2 Hz, who stands 10 s at x = 4.2 m (column 10).
Trajectory walker_who_stops() {
  Trajectory t;
  t.track_id = 7;
  double time = 0.0;
  double x = 0.2;
  for (; x < 4.2 - 1e-9; x += 0.5, time += 0.5) t.points.push_back({time, x, 2.2});
  x = 4.2;
  for (int k = 0; k <= 20; ++k, time += 0.5) t.points.push_back({time, x, 2.2});
  for (x = 4.7; x < 8.0; x += 0.5, time += 0.5) t.points.push_back({time, x, 2.2});
  return t;
}

}  // namespace

TEST(GroundTruth, OneStoppingAgentPutsTheStopMassWhereItStopped) {
  GroundTruthConfig cfg;
  cfg.occupancy_sigma_m = 0.0;
  cfg.value_sigma_m = 0.0;
  cfg.min_time_s = 0.1;
  const GroundTruthPriors p = ground_truth_priors({walker_who_stops()}, 12, 24, 0.4, cfg);
  EXPECT_NEAR(p.occupancy.sum(), 1.0, 1e-5);
  // The stop cell (row 5, col 10) holds the 10 s of standing: nearly all its time is slow.
  EXPECT_TRUE(p.mask[5 * 24 + 10]);
  EXPECT_GT(p.stop.at(5, 10), 0.9F);
  // Where it walked at 1 m/s, no stop, the speed is the walking speed.
  for (int col : {2, 5, 14, 17}) {
    ASSERT_TRUE(p.mask[5 * 24 + col]) << col;
    EXPECT_FLOAT_EQ(p.stop.at(5, col), 0.0F) << col;
    EXPECT_NEAR(p.speed.at(5, col), 1.0, 1e-4) << col;
  }
  // The occupancy peaks at the stop; rows it never visited have no data and no mass.
  float best = 0.0F;
  int best_col = -1;
  for (int c = 0; c < 24; ++c) {
    if (p.occupancy.at(5, c) > best) {
      best = p.occupancy.at(5, c);
      best_col = c;
    }
  }
  EXPECT_EQ(best_col, 10);
  EXPECT_FALSE(p.mask[0]);
  EXPECT_FLOAT_EQ(p.occupancy.at(0, 0), 0.0F);
  EXPECT_NEAR(p.dwell_time.at(5, 10), 10.0 + 0.25, 0.3);
}

TEST(GroundTruth, SmoothingSpreadsTheMassButKeepsTheRatios) {
  const GroundTruthPriors p = ground_truth_priors({walker_who_stops()}, 12, 24, 0.4, {});
  EXPECT_NEAR(p.occupancy.sum(), 1.0, 1e-5);
  EXPECT_GT(p.occupancy.at(4, 10), 0.0F);  // one row off the path, inside σ
  EXPECT_GT(p.stop.at(5, 10), 0.7F);
  EXPECT_LT(p.stop.at(5, 3), 0.05F);
  EXPECT_NEAR(p.speed.at(5, 3), 1.0, 0.05);
  EXPECT_FALSE(p.mask[11 * 24 + 23]);  // far corner
}

TEST(GroundTruth, SparseSamplesStillMarkEveryCellCrossed) {
  Trajectory fast;
  fast.points = {{0.0, 0.2, 0.2}, {1.0, 4.2, 0.2}};  // 10 cells in one sample step
  GroundTruthConfig cfg;
  cfg.occupancy_sigma_m = 0.0;
  cfg.value_sigma_m = 0.0;
  cfg.min_time_s = 0.01;
  const GroundTruthPriors p = ground_truth_priors({fast}, 4, 16, 0.4, cfg);
  for (int c = 0; c <= 10; ++c) EXPECT_TRUE(p.mask[static_cast<std::size_t>(c)]) << c;
  EXPECT_NEAR(p.speed.at(0, 5), 4.0, 1e-4);
}

TEST(GroundTruth, OnlyThePartOfASegmentInsideTheMapIsRasterised) {
  // 2000 km in one second across a 6.4 m wide map: bounded work, the time shared by length.
  Trajectory jump;
  jump.points = {{0.0, -1e6, 0.2}, {1.0, 1e6, 0.2}};
  const GroundTruthPriors p = ground_truth_priors({jump}, 4, 16, 0.4, {});
  EXPECT_NEAR(p.dwell_time.sum(), 6.4 / 2e6, 1e-9);
  EXPECT_GT(p.dwell_time.at(0, 8), 0.0F);
  EXPECT_FLOAT_EQ(p.dwell_time.at(1, 8), 0.0F);
  Trajectory outside;
  outside.points = {{0.0, -5.0, -5.0}, {1.0, -4.0, -5.0}};
  EXPECT_DOUBLE_EQ(ground_truth_priors({outside}, 4, 16, 0.4, {}).dwell_time.sum(), 0.0);
}

TEST(GroundTruth, GapsAreSkippedAndBadInputRefused) {
  Trajectory gap;
  gap.points = {{0.0, 0.2, 0.2}, {10.0, 4.2, 0.2}};
  const GroundTruthPriors p = ground_truth_priors({gap}, 4, 16, 0.4, {});
  EXPECT_EQ(std::count(p.mask.begin(), p.mask.end(), 1), 0);
  EXPECT_NEAR(p.occupancy.sum(), 1.0, 1e-5);  // uniform without data
  Trajectory backwards;
  backwards.points = {{1.0, 0.2, 0.2}, {0.5, 0.4, 0.2}};
  EXPECT_THROW(ground_truth_priors({backwards}, 4, 16, 0.4, {}), harc::InvalidArgument);
  Trajectory nan;
  nan.points = {{0.0, std::nan(""), 0.2}};
  EXPECT_THROW(ground_truth_priors({nan}, 4, 16, 0.4, {}), harc::InvalidArgument);
  EXPECT_THROW(ground_truth_priors({}, 0, 16, 0.4, {}), harc::InvalidArgument);
  EXPECT_THROW(ground_truth_priors({}, 4, 16, -0.4, {}), harc::InvalidArgument);
}
