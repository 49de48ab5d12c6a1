#include "harc/skeleton/dtw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "harc/skeleton/error.hpp"

using namespace harc::skeleton;

namespace {
Series col(std::initializer_list<double> v) {
  Series s(static_cast<Eigen::Index>(v.size()), 1);
  Eigen::Index i = 0;
  for (double x : v) s(i++, 0) = x;
  return s;
}
}  // namespace

TEST(Dtw, IdenticalSeriesAlignOnTheDiagonal) {
  const Series a = col({0, 1, 2, 3, 2});
  const auto r = dtw_align(a, a, -1);
  EXPECT_DOUBLE_EQ(r.cost, 0.0);
  ASSERT_EQ(r.path.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(r.path[i], std::make_pair(i, i));
}

TEST(Dtw, ARepeatedSampleIsAbsorbedByTheWarp) {
  // b is a with its peak held twice: DTW cost 0 and the path maps both copies onto one sample
  const Series a = col({0, 1, 5, 1, 0});
  const Series b = col({0, 1, 5, 5, 1, 0});
  const auto r = dtw_align(a, b, -1);
  EXPECT_DOUBLE_EQ(r.cost, 0.0);
  const std::vector<std::pair<int, int>> expect{{0, 0}, {1, 1}, {2, 2}, {2, 3}, {3, 4}, {4, 5}};
  EXPECT_EQ(r.path, expect);
  EXPECT_DOUBLE_EQ(dtw_distance(a, b, -1), 0.0);
}

TEST(Dtw, KnownCostByHand) {
  // a = (0, 2), b = (1, 1, 3): best path (0,0) (0,1) (1,2): |0-1| + |0-1| + |2-3| = 3? or
  // (0,0) (1,1) (1,2): 1 + 1 + 1 = 3 — both 3; the unconstrained optimum is 3.
  EXPECT_DOUBLE_EQ(dtw_distance(col({0, 2}), col({1, 1, 3}), -1), 3.0);
}

TEST(Dtw, SakoeChibaBandForbidsLargeShifts) {
  // b is a shifted by 3 samples: free DTW absorbs the shift, a band of 1 cannot
  const Series a = col({0, 0, 0, 0, 9, 0, 0, 0, 0, 0});
  const Series b = col({0, 0, 0, 0, 0, 0, 0, 9, 0, 0});
  EXPECT_DOUBLE_EQ(dtw_distance(a, b, -1), 0.0);
  const double banded = dtw_distance(a, b, 1);
  EXPECT_GT(banded, 9.0);
  EXPECT_DOUBLE_EQ(banded, dtw_align(a, b, 1).cost);
  for (const auto& [i, j] : dtw_align(a, b, 1).path) EXPECT_LE(std::abs(i - j), 1);
}

TEST(Dtw, ABandTooNarrowToConnectEndsWithInfiniteCostNotAnEndlessWalk) {
  // na = 5, nb = 3, band 0: only (0,0), (2,1), (4,2) are allowed and none is reachable from
  // the previous. The walk back used to stall at j = 0 and grow its path until bad_alloc.
  const Series a = col({0, 1, 2, 3, 4});
  const Series b = col({0, 2, 4});
  const auto r = dtw_align(a, b, 0);
  EXPECT_TRUE(std::isinf(r.cost));
  EXPECT_TRUE(std::isinf(dtw_distance(a, b, 0)));
  ASSERT_FALSE(r.path.empty());
  EXPECT_EQ(r.path.front(), std::make_pair(0, 0));
  EXPECT_EQ(r.path.back(), std::make_pair(4, 2));
  EXPECT_LE(r.path.size(), 7u);  // at most na + nb - 1 steps
}

TEST(Dtw, DtwKMeansGroupsOnePathAtTwoSpeeds) {
  // two shapes (a bump and a ramp), each at a slow and a fast speed, with noise
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0, 0.02);
  std::vector<Series> s;
  std::vector<int> shape;
  for (int rep = 0; rep < 10; ++rep)
    for (int kind = 0; kind < 2; ++kind) {
      const double speed = rep % 2 ? 1.0 : 1.6;
      Series x(24, 2);
      for (int t = 0; t < 24; ++t) {
        const double u = std::min(1.0, speed * t / 23.0);
        x(t, 0) = kind == 0 ? std::sin(3.14159 * u) + n(rng) : u + n(rng);
        x(t, 1) = kind == 0 ? n(rng) : 0.5 * u + n(rng);
      }
      s.push_back(x);
      shape.push_back(kind);
    }
  const auto r = dtw_kmeans(s, 2, 10, 6, rng);
  for (std::size_t i = 1; i < s.size(); ++i)
    EXPECT_EQ(r.labels[i] == r.labels[0], shape[i] == shape[0]) << i;
}

namespace {
// A 3-D curve sampled at n frames with the time warp u = s − a·sin(2πs) (monotone for a < 0.16).
Series curve(int n, double warp, int kind = 0) {
  Series x(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    const double u = s - warp * std::sin(2 * 3.14159265358979 * s);
    if (kind == 0) x.row(i) << std::sin(3.14159265358979 * u), u * u, 0.5 * std::cos(2 * u);
    else x.row(i) << u, 0.3 * std::sin(6 * u), -0.4 * u;
  }
  return x;
}
}  // namespace

// The generator's speed spread: a copy 0.75 × and 1.35 × as long, non-uniformly warped, is at
// DTW distance ≈ 0 under the 0.3 band; a lock-step comparison and another path are not.
TEST(Dtw, ATimeWarpedCopyIsAtDistanceNearZero) {
  const Series a = curve(40, 0.0);
  double step = 0;  // mean distance between consecutive samples: the sampling's own error scale
  for (Eigen::Index i = 1; i < a.rows(); ++i) step += (a.row(i) - a.row(i - 1)).norm();
  step /= static_cast<double>(a.rows() - 1);
  for (int n : {30, 54}) {
    const Series b = curve(n, 0.12);
    const double warped = dtw_normalised(a, b, 0.3);
    EXPECT_LT(warped, 0.5 * step) << n << " frames: only the sampling's residual is left";
    EXPECT_GT(dtw_normalised(a, b, 0.01), 2 * warped) << "a 1-frame band cannot follow the warp";
    EXPECT_GT(dtw_normalised(a, curve(n, 0.0, 1), 0.3), 10 * warped) << "another path";
  }
  EXPECT_EQ(dtw_band_for(40, 54, 0.3), 17);
  EXPECT_THROW(dtw_band_for(40, 54, 0.0), SkeletonError);
}

TEST(Dtw, KMedoidsGroupsVariableLengthGesturesByPath) {
  std::mt19937_64 rng(3);
  std::vector<Series> s;
  std::vector<int> kind;
  for (int rep = 0; rep < 12; ++rep)
    for (int k = 0; k < 2; ++k) {
      const int n = 20 + (rep * 7) % 17;  // 20…36 frames: the 0.75–1.35 × spread around 27
      s.push_back(curve(n, 0.02 * (rep % 6), k));
      kind.push_back(k);
    }
  const auto r = dtw_kmedoids(s, 2, 10, 0.3, rng);
  ASSERT_EQ(r.medoids.size(), 2u);
  for (std::size_t i = 1; i < s.size(); ++i)
    EXPECT_EQ(r.labels[i] == r.labels[0], kind[i] == kind[0]) << i;
  EXPECT_THROW(dtw_kmedoids(std::vector<Series>(1, s[0]), 2, 5, 0.3, rng), SkeletonError);
}

TEST(Dtw, RejectsMismatchedSeries) {
  EXPECT_THROW(dtw_distance(Series(0, 1), col({1}), -1), SkeletonError);
  EXPECT_THROW(dtw_distance(Series::Zero(3, 2), Series::Zero(3, 1), -1), SkeletonError);
}
