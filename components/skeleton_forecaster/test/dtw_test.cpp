#include "harc/skeleton/dtw.hpp"

#include <gtest/gtest.h>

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

TEST(Dtw, RejectsMismatchedSeries) {
  EXPECT_THROW(dtw_distance(Series(0, 1), col({1}), -1), SkeletonError);
  EXPECT_THROW(dtw_distance(Series::Zero(3, 2), Series::Zero(3, 1), -1), SkeletonError);
}
