#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace harc {
namespace {

constexpr const char* kUsage = "usage: demo_tool --in FILE\n";

// What run_tool printed on stderr, and the status it returned, for one body.
struct Outcome {
  int status;
  std::string stderr_text;
};

template <class Body>
Outcome run_captured(Body body) {
  testing::internal::CaptureStderr();
  const int status = run_tool("demo_tool", kUsage, body);
  return {status, testing::internal::GetCapturedStderr()};
}

TEST(RunToolTest, ABodyThatReturnsGivesItsStatusAndPrintsNothing) {
  const Outcome o = run_captured([] { return 3; });
  EXPECT_EQ(o.status, 3);
  EXPECT_EQ(o.stderr_text, "");
}

TEST(RunToolTest, AUsageErrorIsOneLineThenTheUsageAndStatusTwo) {
  const Outcome o = run_captured([]() -> int { throw UsageError("unknown option --bogus"); });
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, std::string("demo_tool: unknown option --bogus\n") + kUsage);
}

TEST(RunToolTest, AConfigErrorIsOneLineWithoutTheUsageAndStatusTwo) {
  const Outcome o = run_captured([]() -> int { throw ConfigError("map.yaml:3:1: bad cell"); });
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "demo_tool: map.yaml:3:1: bad cell\n");
}

TEST(RunToolTest, AnyOtherExceptionIsOneLineAndStatusOne) {
  Outcome o = run_captured([]() -> int { throw FormatError("truncated at byte 12"); });
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.stderr_text, "demo_tool: truncated at byte 12\n");
  o = run_captured([]() -> int { throw std::runtime_error("disk full"); });
  EXPECT_EQ(o.status, 1);
  EXPECT_EQ(o.stderr_text, "demo_tool: disk full\n");
}

}  // namespace
}  // namespace harc
