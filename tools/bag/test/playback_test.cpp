#include "harc/bag/playback.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace harc::bag {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::hours(1);

TEST(PlaybackClock, KeepsRecordedSpacingScaledByRate) {
  PlaybackClock real(5'000'000'000ull, t0, 1.0);
  EXPECT_EQ(real.due(5'000'000'000ull), t0);
  EXPECT_EQ(real.due(5'250'000'000ull), t0 + milliseconds(250));
  EXPECT_EQ(real.due(5'750'000'000ull), t0 + milliseconds(750));
  PlaybackClock fast(5'000'000'000ull, t0, 2.0);
  EXPECT_EQ(fast.due(6'000'000'000ull), t0 + milliseconds(500));
  PlaybackClock slow(0, t0, 0.5);
  EXPECT_EQ(slow.due(1'000'000'000ull), t0 + milliseconds(2000));
  EXPECT_EQ(real.gaps_shortened() + real.backward_jumps(), 0u);
}

TEST(PlaybackClock, AMessageBeforeTheFirstPlaysAtOnce) {
  PlaybackClock c(5'000'000'000ull, t0, 1.0);
  EXPECT_EQ(c.due(4'000'000'000ull), t0);
  EXPECT_EQ(c.backward_jumps(), 1u);
}

TEST(PlaybackClock, AnAbsurdJumpCostsAtMostMaxGapAndTimingResumes) {
  const uint64_t base = 1'000'000'000ull;
  PlaybackClock c(base, t0, 1.0, seconds(5));
  EXPECT_EQ(c.due(base + 10'000'000), t0 + milliseconds(10));
  // One log time pushed by 2^56 ns (2.3 years): a 5 s pause, not years.
  EXPECT_EQ(c.due(base + 20'000'000 + (1ull << 56)), t0 + milliseconds(5010));
  EXPECT_EQ(c.gaps_shortened(), 1u);
  // Back to the real times: at once, then the recorded spacing again.
  EXPECT_EQ(c.due(base + 30'000'000), t0 + milliseconds(5010));
  EXPECT_EQ(c.backward_jumps(), 1u);
  EXPECT_EQ(c.due(base + 40'000'000), t0 + milliseconds(5020));
}

TEST(PlaybackClock, TheLargestLogTimesDoNotOverflow) {
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  PlaybackClock c(0, t0, 1e-3, std::chrono::hours(24));  // the slowest rate, longest gap
  const auto d = c.due(max);
  const auto expected = std::chrono::nanoseconds(std::chrono::hours(24) * 1000);  // 1 day / 1e-3
  EXPECT_NEAR(static_cast<double>((d - t0).count()), static_cast<double>(expected.count()), 1e3);
  EXPECT_EQ(c.due(max), d);  // no gap
  PlaybackClock first_is_max(max, t0, 1.0);
  EXPECT_EQ(first_is_max.due(max), t0);
  EXPECT_EQ(first_is_max.due(0), t0);  // back in time: at once
  // Saturates instead of wrapping when the sum would leave the clock's range.
  PlaybackClock far(0, std::chrono::steady_clock::time_point::max() - seconds(1), 1.0);
  EXPECT_EQ(far.due(3'000'000'000ull), std::chrono::steady_clock::time_point::max());
}

TEST(PlaybackClock, RejectsBadRatesAndGaps) {
  const auto now = std::chrono::steady_clock::now();
  EXPECT_THROW(PlaybackClock(0, now, 0.0), harc::InvalidArgument);
  EXPECT_THROW(PlaybackClock(0, now, -1.0), harc::InvalidArgument);
  EXPECT_THROW(PlaybackClock(0, now, std::nan("")), harc::InvalidArgument);
  EXPECT_THROW(PlaybackClock(0, now, 1.0, seconds(0)), harc::InvalidArgument);
  EXPECT_THROW(PlaybackClock(0, now, 1.0, std::chrono::hours(25)), harc::InvalidArgument);
}

TEST(TimingStats, AbsoluteErrors) {
  TimingStats s;
  EXPECT_EQ(s.mean_abs_us(), 0.0);
  EXPECT_EQ(s.percentile_abs_us(99), 0.0);
  for (int64_t e : {1000, -3000, 2000, 10000}) s.add(e);
  EXPECT_EQ(s.count(), 4u);
  EXPECT_DOUBLE_EQ(s.mean_abs_us(), 4.0);
  EXPECT_DOUBLE_EQ(s.max_abs_us(), 10.0);
  EXPECT_DOUBLE_EQ(s.percentile_abs_us(50), 2.0);
  EXPECT_DOUBLE_EQ(s.percentile_abs_us(75), 3.0);
  EXPECT_DOUBLE_EQ(s.percentile_abs_us(100), 10.0);
}

TEST(TimingStats, LargeErrorsKeepAboutSixPercent) {
  TimingStats s;
  for (int i = 0; i < 99; ++i) s.add(5'000);  // 5 us
  s.add(123'456'789);                         // 123 ms
  EXPECT_DOUBLE_EQ(s.percentile_abs_us(99), 5.0);
  EXPECT_DOUBLE_EQ(s.max_abs_us(), 123456.789);
  const double p100 = s.percentile_abs_us(100);
  EXPECT_LE(p100, 123456.789);
  EXPECT_GE(p100, 123456.789 / 1.07);
  s.add(std::numeric_limits<int64_t>::min());  // no overflow in abs()
  EXPECT_DOUBLE_EQ(s.max_abs_us(), 9223372036854775.808);
}

}  // namespace
}  // namespace harc::bag
