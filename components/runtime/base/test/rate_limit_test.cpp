#include <harc/base/error.hpp>
#include <harc/base/rate_limit.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace harc {
namespace {

TEST(RateLimiter, PassesTheBurstThenTheRate) {
  RateLimiter limit(10.0, 3.0);
  const Time t0(1'000'000'000);
  EXPECT_TRUE(limit.admit(t0));
  EXPECT_TRUE(limit.admit(t0));
  EXPECT_TRUE(limit.admit(t0));
  EXPECT_FALSE(limit.admit(t0));
  EXPECT_FALSE(limit.admit(t0 + 50ms));  // half a token
  EXPECT_TRUE(limit.admit(t0 + 100ms));  // one token after 1/10 s
  EXPECT_FALSE(limit.admit(t0 + 100ms));
  EXPECT_EQ(limit.take_suppressed(), 3u);
  EXPECT_EQ(limit.take_suppressed(), 0u);
  EXPECT_EQ(limit.suppressed_total(), 3u);
}

TEST(RateLimiter, RefillStopsAtTheBurst) {
  RateLimiter limit(1000.0, 2.0);
  const Time t0(0);
  EXPECT_TRUE(limit.admit(t0));
  int passed = 0;
  for (int i = 0; i < 10; ++i) passed += limit.admit(t0 + 1h) ? 1 : 0;
  EXPECT_EQ(passed, 2);
}

TEST(RateLimiter, TimeGoingBackwardsGivesNoTokens) {
  RateLimiter limit(1.0, 1.0);
  EXPECT_TRUE(limit.admit(Time(10'000'000'000)));
  EXPECT_FALSE(limit.admit(Time(0)));
  EXPECT_FALSE(limit.admit(Time(10'500'000'000)));
  EXPECT_TRUE(limit.admit(Time(11'000'000'000)));
}

TEST(RateLimiter, RejectsNonsense) {
  EXPECT_THROW(RateLimiter(0.0, 1.0), InvalidArgument);
  EXPECT_THROW(RateLimiter(1.0, 0.5), InvalidArgument);
  EXPECT_THROW(RateLimiter(std::nan(""), 1.0), InvalidArgument);
}

}  // namespace
}  // namespace harc
