#include "harc/bag/playback.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace harc::bag {
namespace {

using std::chrono::milliseconds;

TEST(PlaybackClock, KeepsRecordedSpacingScaledByRate) {
  const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::hours(1);
  PlaybackClock real(5'000'000'000ull, t0, 1.0);
  EXPECT_EQ(real.due(5'000'000'000ull), t0);
  EXPECT_EQ(real.due(5'250'000'000ull), t0 + milliseconds(250));
  EXPECT_EQ(real.due(4'000'000'000ull), t0);  // before the first: at once
  PlaybackClock fast(5'000'000'000ull, t0, 2.0);
  EXPECT_EQ(fast.due(6'000'000'000ull), t0 + milliseconds(500));
  PlaybackClock slow(0, t0, 0.5);
  EXPECT_EQ(slow.due(1'000'000'000ull), t0 + milliseconds(2000));
}

TEST(PlaybackClock, RejectsBadRates) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(PlaybackClock(0, t0, 0.0), harc::InvalidArgument);
  EXPECT_THROW(PlaybackClock(0, t0, -1.0), harc::InvalidArgument);
  EXPECT_THROW(PlaybackClock(0, t0, std::nan("")), harc::InvalidArgument);
}

TEST(TimingStats, AbsoluteErrors) {
  TimingStats s;
  EXPECT_EQ(s.mean_abs_us(), 0.0);
  for (int64_t e : {1000, -3000, 2000, 10000}) s.add(e);
  EXPECT_DOUBLE_EQ(s.mean_abs_us(), 4.0);
  EXPECT_DOUBLE_EQ(s.max_abs_us(), 10.0);
  EXPECT_DOUBLE_EQ(s.percentile_abs_us(50), 2.0);
  EXPECT_DOUBLE_EQ(s.percentile_abs_us(75), 3.0);
}

}  // namespace
}  // namespace harc::bag
