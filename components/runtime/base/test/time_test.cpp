#include <harc/base/time.hpp>

#include <gtest/gtest.h>

namespace harc {
namespace {

TEST(TimeTest, SecondsRoundToTheNearestNanosecond) {
  EXPECT_EQ(Time::from_seconds(0.1).nanoseconds(), 100'000'000);
  EXPECT_EQ(from_seconds(1e-9 * 0.6).count(), 1);
  EXPECT_EQ(from_milliseconds(2.5).count(), 2'500'000);
  EXPECT_DOUBLE_EQ(to_milliseconds(Duration(1'500'000)), 1.5);
}

TEST(TimeTest, SplitKeepsNanosecondsNonNegativeForAnySign) {
  const auto a = split_seconds(Time(1'250'000'000));
  EXPECT_EQ(a.sec, 1);
  EXPECT_EQ(a.nanosec, 250'000'000u);
  const auto b = split_seconds(Time(-250'000'000));
  EXPECT_EQ(b.sec, -1);
  EXPECT_EQ(b.nanosec, 750'000'000u);
  EXPECT_EQ(join_seconds(b.sec, b.nanosec), Time(-250'000'000));
  EXPECT_EQ(join_seconds(a.sec, a.nanosec), Time(1'250'000'000));
}

TEST(TimeTest, Arithmetic) {
  const Time t(100);
  EXPECT_EQ((t + 5ns) - t, 5ns);
  EXPECT_LT(t, t + 1ns);
}

}  // namespace
}  // namespace harc
