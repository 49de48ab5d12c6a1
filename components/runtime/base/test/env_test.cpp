// env_integer: the one parser of $HARC_* integers.
#include <harc/base/env.hpp>
#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace harc {
namespace {

constexpr const char* kVar = "HARC_ENV_TEST_VALUE";

TEST(EnvInteger, UnsetOrEmptyIsNothing) {
  unsetenv(kVar);
  EXPECT_FALSE(env_integer(kVar, "a number").has_value());
  setenv(kVar, "", 1);
  EXPECT_FALSE(env_integer(kVar, "a number").has_value());
  unsetenv(kVar);
}

TEST(EnvInteger, ReadsSignedDecimals) {
  setenv(kVar, "1024", 1);
  EXPECT_EQ(env_integer(kVar, "a number"), 1024);
  setenv(kVar, "-7", 1);
  EXPECT_EQ(env_integer(kVar, "a number"), -7);
  unsetenv(kVar);
}

TEST(EnvInteger, AnythingElseIsAConfigErrorNamingTheVariableAndTheText) {
  for (const char* bad : {"lots", "12k", "30us", " 5", "1.5", "99999999999999999999"}) {
    setenv(kVar, bad, 1);
    try {
      env_integer(kVar, "microseconds");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(kVar), std::string::npos) << what;
      EXPECT_NE(what.find("expected microseconds"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("'") + bad + "'"), std::string::npos) << what;
    }
  }
  unsetenv(kVar);
}

}  // namespace
}  // namespace harc
