#include <harc/base/diagnostics.hpp>
#include <harc/base/error.hpp>

#include <gtest/gtest.h>

namespace harc {
namespace {

TEST(DiagnosticsTest, TakeReturnsInOrderAndEmpties) {
  Diagnostics d;
  d.info("a");
  d.error("b");
  const auto out = d.take();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], (Diagnostic{LogLevel::kInfo, "a"}));
  EXPECT_EQ(out[1], (Diagnostic{LogLevel::kError, "b"}));
  EXPECT_TRUE(d.empty());
  EXPECT_TRUE(d.take().empty());
}

TEST(DiagnosticsTest, AFloodIsBoundedAndCounted) {
  Diagnostics d(3);
  for (int i = 0; i < 1000; ++i) d.report(i == 500 ? LogLevel::kError : LogLevel::kInfo, "x");
  const auto out = d.take();
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out.back().text, "997 more diagnostics suppressed");
  EXPECT_EQ(out.back().level, LogLevel::kError);
  EXPECT_EQ(d.dropped(), 997u);
  d.info("y");
  EXPECT_EQ(d.take().size(), 1u);
}

TEST(DiagnosticsTest, LevelNames) {
  EXPECT_EQ(parse_log_level("warn"), LogLevel::kWarn);
  EXPECT_STREQ(to_string(LogLevel::kError), "error");
  EXPECT_THROW(parse_log_level("loud"), ConfigError);
}

}  // namespace
}  // namespace harc
