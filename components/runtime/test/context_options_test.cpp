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

}  // namespace
}  // namespace harc
