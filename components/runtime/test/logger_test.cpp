#include <harc/runtime/logger.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace harc {
namespace {

// A flood of lines prints the burst, then nothing more than the rate allows, and the next
// printed line says how many were dropped.
TEST(Logger, RateLimitBoundsAFlood) {
  Logger log("flood");
  log.set_rate_limit(1.0, 5.0);
  testing::internal::CaptureStderr();
  for (int i = 0; i < 10000; ++i) log.warn("line ", i);
  const std::string out = testing::internal::GetCapturedStderr();
  size_t lines = 0;
  for (char c : out) lines += c == '\n' ? 1 : 0;
  EXPECT_GE(lines, 5u);
  EXPECT_LE(lines, 7u);  // the burst, plus at most one refill and its "suppressed" line
  EXPECT_GE(log.suppressed_lines(), 9993u);
}

TEST(Logger, CutsOverlongLines) {
  Logger log("long");
  testing::internal::CaptureStderr();
  log.info(std::string(100000, 'x'));
  const std::string out = testing::internal::GetCapturedStderr();
  EXPECT_LT(out.size(), Logger::kMaxLineBytes + 200);
  EXPECT_NE(out.find("more bytes cut"), std::string::npos);
}

TEST(Logger, SaysHowManyWereSuppressed) {
  Logger log("count");
  log.set_rate_limit(1000.0, 1.0);
  testing::internal::CaptureStderr();
  log.warn("first");
  log.warn("dropped");
  log.warn("dropped");
  const std::string out = testing::internal::GetCapturedStderr();
  EXPECT_NE(out.find("first"), std::string::npos);
  EXPECT_EQ(log.suppressed_lines(), 2u);
}

}  // namespace
}  // namespace harc
