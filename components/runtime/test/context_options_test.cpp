// Process-context options resolved from the environment.
#include <harc/base/check.hpp>
#include <harc/runtime/context.hpp>

#include <gtest/gtest.h>

#include <cstdlib>

namespace harc {
namespace {

TEST(ShmSegment, ExplicitThenEnvironmentThenDefault) {
  unsetenv("HARC_SHM_SEGMENT_KIB");
  EXPECT_FALSE(resolve_shm_segment_bytes(std::nullopt).has_value());
  setenv("HARC_SHM_SEGMENT_KIB", "1024", 1);
  EXPECT_EQ(resolve_shm_segment_bytes(std::nullopt), size_t{1} << 20);
  EXPECT_EQ(resolve_shm_segment_bytes(size_t{4} << 20), size_t{4} << 20);  // explicit wins
  unsetenv("HARC_SHM_SEGMENT_KIB");
}

TEST(ShmSegment, BadValuesAreConfigErrorsNamingTheSource) {
  for (const char* bad : {"lots", "12k", "-5", "16", "99999999999"}) {
    setenv("HARC_SHM_SEGMENT_KIB", bad, 1);
    try {
      resolve_shm_segment_bytes(std::nullopt);
      ADD_FAILURE() << "accepted HARC_SHM_SEGMENT_KIB=" << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("HARC_SHM_SEGMENT_KIB"), std::string::npos) << e.what();
    }
  }
  unsetenv("HARC_SHM_SEGMENT_KIB");
  EXPECT_THROW(resolve_shm_segment_bytes(size_t{1000}), ConfigError);
}

TEST(ExecutorSpin, ExplicitThenEnvironmentThenDefault) {
  unsetenv("HARC_EXECUTOR_SPIN_US");
  EXPECT_EQ(resolve_executor_spin(std::nullopt), Executor::kDefaultSpinBudget);
  setenv("HARC_EXECUTOR_SPIN_US", "30", 1);
  EXPECT_EQ(resolve_executor_spin(std::nullopt).count(), 30);
  EXPECT_EQ(resolve_executor_spin(std::chrono::microseconds(0)).count(), 0);  // explicit wins
  unsetenv("HARC_EXECUTOR_SPIN_US");
}

TEST(ExecutorSpin, BadValuesAreConfigErrorsNamingTheSource) {
  for (const char* bad : {"fast", "30us", "-1", "1001"}) {
    setenv("HARC_EXECUTOR_SPIN_US", bad, 1);
    try {
      resolve_executor_spin(std::nullopt);
      ADD_FAILURE() << "accepted HARC_EXECUTOR_SPIN_US=" << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("HARC_EXECUTOR_SPIN_US"), std::string::npos) << e.what();
    }
  }
  unsetenv("HARC_EXECUTOR_SPIN_US");
  EXPECT_THROW(resolve_executor_spin(std::chrono::microseconds(5000)), ConfigError);
}

}  // namespace
}  // namespace harc
