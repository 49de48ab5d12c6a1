#include "harc/skeleton/online.hpp"

#include <gtest/gtest.h>

using namespace harc::skeleton;

namespace {
RawSkeleton frame(double t, double x = 0.0) {
  RawSkeleton s;
  s.stamp = harc::Time::from_seconds(t);
  for (int j = 0; j < kJoints; ++j)
    s.positions.push_back({x + 0.01 * j, 0.0, 1.0}), s.tracking.push_back(2);
  return s;
}
}  // namespace

TEST(Online, ForecastsAfterTwelveFramesAndHandlesStamps) {
  ZeroVelocity zv;
  OnlineForecaster on(zv);
  Forecast f;
  for (int i = 0; i < 11; ++i)
    EXPECT_EQ(on.push(frame(i / 30.0, i * 0.01), &f), OnlineStatus::kWarmingUp);
  EXPECT_EQ(on.push(frame(11 / 30.0, 0.11), &f), OnlineStatus::kForecast);
  EXPECT_NEAR(f.mean[0](kSpineBase, 0), 0.11, 1e-12);
  EXPECT_EQ(on.push(frame(11 / 30.0, 0.5), &f), OnlineStatus::kDuplicate);
  EXPECT_EQ(on.push(frame(5 / 30.0, 0.5), &f), OnlineStatus::kOutOfOrder);
  // two frames missing: interpolated, still forecasting, history stays uniform
  EXPECT_EQ(on.push(frame(14 / 30.0, 0.14), &f), OnlineStatus::kForecast);
  EXPECT_EQ(on.history_size(), kObserved);
  // a long gap resets
  EXPECT_EQ(on.push(frame(2.0, 0.0), &f), OnlineStatus::kGapReset);
  EXPECT_EQ(on.history_size(), 1);
}

TEST(Online, RejectsBadFramesWithoutLosingTheHistory) {
  ZeroVelocity zv;
  OnlineForecaster on(zv);
  Forecast f;
  for (int i = 0; i < 12; ++i) on.push(frame(i / 30.0), &f);
  std::string why;
  RawSkeleton nan = frame(12 / 30.0);
  nan.positions[kHandR][0] = std::nan("");
  EXPECT_EQ(on.push(nan, &f, &why), OnlineStatus::kRejected);
  EXPECT_NE(why.find("HandRight"), std::string::npos);
  RawSkeleton short_one = frame(12 / 30.0);
  short_one.positions.resize(20);
  short_one.tracking.resize(20);
  EXPECT_EQ(on.push(short_one, &f, &why), OnlineStatus::kRejected);
  EXPECT_NE(why.find("20 joints"), std::string::npos);
  RawSkeleton bad_state = frame(12 / 30.0);
  bad_state.tracking[3] = 7;
  EXPECT_EQ(on.push(bad_state, &f, &why), OnlineStatus::kRejected);
  EXPECT_EQ(on.history_size(), kObserved);
  // a NaN on a joint the sensor says it does not track is just a missing joint
  RawSkeleton untracked_nan = frame(12 / 30.0);
  untracked_nan.positions[kHandR][0] = std::nan("");
  untracked_nan.tracking[kHandR] = 0;
  ASSERT_EQ(on.push(untracked_nan, &f), OnlineStatus::kForecast);
  EXPECT_TRUE(f.mean[0].allFinite());
  RawSkeleton lost = frame(13 / 30.0);
  lost.person_tracked = false;
  EXPECT_EQ(on.push(lost, &f), OnlineStatus::kPersonLost);
  EXPECT_EQ(on.history_size(), 0);
}
