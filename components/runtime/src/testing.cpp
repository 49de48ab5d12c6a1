#include <harc/runtime/testing.hpp>

#include <unistd.h>

#include <cstdlib>

namespace harc::testing {

int unique_domain_id() {
  if (const char* env = std::getenv("HARC_TEST_DOMAIN_ID"); env != nullptr && *env != '\0')
    return std::atoi(env);
  // 100..199: away from the default domain 0 that a developer's running stack uses.
  return 100 + static_cast<int>(getpid() % 100);
}

ContextOptions test_context_options(ClockType clock) {
  ContextOptions o;
  o.domain_id = unique_domain_id();
  o.process_name = "harc_test";
  o.clock = clock;
  return o;
}

}  // namespace harc::testing
