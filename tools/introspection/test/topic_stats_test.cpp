#include "harc/introspection/topic_stats.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "harc/introspection/cli_args.hpp"

namespace harc::introspection {
namespace {

TEST(RateMeter, RateAndPeriodsFromArrivals) {
  RateMeter m(10);
  EXPECT_EQ(m.rate_hz(), 0.0);
  for (int i = 0; i <= 20; ++i)
    m.arrival(int64_t{1'000'000'000} + i * int64_t{100'000'000} + (i % 2) * 10'000'000);
  EXPECT_NEAR(m.rate_hz(), 10.0, 1e-9);  // periods alternate 0.11 / 0.09
  const auto p = m.periods();
  EXPECT_EQ(p.samples, 10u);
  EXPECT_NEAR(p.min, 0.09, 1e-9);
  EXPECT_NEAR(p.max, 0.11, 1e-9);
  EXPECT_NEAR(p.stddev, 0.01, 1e-9);
  EXPECT_THAT(m.report(), ::testing::HasSubstr("average rate: 10.000 Hz"));
}

TEST(BandwidthMeter, BytesOverTheSpan) {
  BandwidthMeter b(100);
  for (int i = 0; i <= 10; ++i) b.sample(i * int64_t{100'000'000}, 1000);
  EXPECT_NEAR(b.bytes_per_second(), 10000.0, 1e-6);  // 10 kB over 1 s
  EXPECT_EQ(human_bytes(10000), "10.00 KB");
}

TEST(Args, FlagsOptionsAndPositionals) {
  Args a({"/chatter", "-n", "3", "--json", "--rate=2.5", "-1.5"}, {"--json", "-v"},
         {"-n", "--rate"});
  EXPECT_TRUE(a.flag("--json"));
  EXPECT_FALSE(a.flag("-v"));
  EXPECT_EQ(a.integer("-n", 0, 1, 10), 3);
  EXPECT_DOUBLE_EQ(a.number("--rate", 1, 0.1, 100), 2.5);
  EXPECT_EQ(a.positionals(), (std::vector<std::string>{"/chatter", "-1.5"}));
  EXPECT_THROW(Args({"--bogus"}, {}, {}), UsageError);
  EXPECT_THROW(Args({"-n"}, {}, {"-n"}), UsageError);
  EXPECT_THROW(Args({"-n", "x"}, {}, {"-n"}).integer("-n", 0, 0, 5), UsageError);
  EXPECT_THROW(Args({"-n", "9"}, {}, {"-n"}).integer("-n", 0, 0, 5), UsageError);
}

}  // namespace
}  // namespace harc::introspection
