#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace harc {
namespace {

using ::testing::HasSubstr;

double checked_sqrt(double x, int tries) {
  HARC_THROW_UNLESS(x >= 0.0 && tries > 0, x, tries);
  return x;
}

TEST(ErrorTest, EveryClassDerivesFromTheOneRoot) {
  EXPECT_THROW(throw InvalidArgument("a"), Error);
  EXPECT_THROW(throw ConfigError("a"), Error);
  EXPECT_THROW(throw UsageError("a"), ConfigError);
  EXPECT_THROW(throw FormatError("a"), Error);
  EXPECT_THROW(throw IoError("a"), Error);
  EXPECT_THROW(throw DdsError("a"), Error);
}

TEST(ErrorTest, ConfigurationErrorsExitTwoEverythingElseOne) {
  EXPECT_EQ(exit_status_for(ConfigError("x")), 2);
  EXPECT_EQ(exit_status_for(UsageError("x")), 2);
  EXPECT_EQ(exit_status_for(FormatError("x")), 1);
  EXPECT_EQ(exit_status_for(std::runtime_error("x")), 1);
}

TEST(CheckTest, ThrowUnlessNamesTheConditionAndEachValue) {
  try {
    checked_sqrt(-2.5, 3);
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("requirement 'x >= 0.0 && tries > 0' failed at"));
    EXPECT_THAT(e.what(), HasSubstr("error_test.cpp:"));
    EXPECT_THAT(e.what(), HasSubstr("(x = -2.5, tries = 3)"));
  }
  EXPECT_EQ(checked_sqrt(4.0, 1), 4.0);
}

TEST(CheckTest, ArgumentNamesSplitAtTopLevelCommasOnly) {
  EXPECT_EQ(detail::split_argument_names("a, f(b, c), v[1, 2], d"),
            (std::vector<std::string>{"a", "f(b, c)", "v[1, 2]", "d"}));
  EXPECT_EQ(detail::split_argument_names("p->x, y"), (std::vector<std::string>{"p->x", "y"}));
}

TEST(CheckTest, ThrowUnlessWithoutValues) {
  const int n = 0;
  EXPECT_THROW(HARC_THROW_UNLESS(n > 0), InvalidArgument);
}

TEST(CheckDeathTest, AssertAbortsWithTheCondition) {
  const int n = 0;
  EXPECT_DEATH(HARC_ASSERT(n == 1), "internal invariant 'n == 1' broken");
}

}  // namespace
}  // namespace harc
