#include <gtest/gtest.h>
#include <sched.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <harc/base/error.hpp>
#include <harc/base/realtime.hpp>

#include <atomic>
#include <thread>

namespace harc {
namespace {

TEST(Realtime, ParsesPrioritiesAndRejectsTheRest) {
  EXPECT_EQ(parse_realtime_priority("0", "--realtime"), 0);
  EXPECT_EQ(parse_realtime_priority("50", "--realtime"), 50);
  EXPECT_EQ(parse_realtime_priority("99", "--realtime"), 99);
  for (const char* bad : {"100", "-1", "fifo", "", "5.5", "nan"}) {
    try {
      parse_realtime_priority(bad, "--realtime");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("--realtime"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(set_process_realtime_priority(100), ConfigError);
}

TEST(Realtime, EnvironmentIsOptionalAndChecked) {
  unsetenv("HARC_REALTIME_PRIORITY");
  EXPECT_FALSE(realtime_priority_from_environment());
  setenv("HARC_REALTIME_PRIORITY", "20", 1);
  EXPECT_EQ(realtime_priority_from_environment(), 20);
  setenv("HARC_REALTIME_PRIORITY", "high", 1);
  EXPECT_THROW(realtime_priority_from_environment(), ConfigError);
  unsetenv("HARC_REALTIME_PRIORITY");
}

// Needs the right to use SCHED_FIFO (CI runs as root); without it the refusal is the tested
// behaviour instead, so the test asserts one or the other, never neither.
TEST(Realtime, SetsEveryExistingThreadAndNewThreadsInheritIt) {
  std::atomic<bool> stop{false};
  std::atomic<int> before_policy{-1};
  std::thread existing([&] {
    while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    before_policy = sched_getscheduler(0);
  });
  rlimit rt{};
  getrlimit(RLIMIT_RTPRIO, &rt);
  bool allowed = true;
  try {
    set_process_realtime_priority(10);
  } catch (const ConfigError& e) {
    allowed = false;
    EXPECT_NE(std::string(e.what()).find("cannot set SCHED_FIFO priority 10"), std::string::npos);
  }
  int created_policy = -1;
  std::thread created([&] { created_policy = sched_getscheduler(0); });
  created.join();
  stop = true;
  existing.join();
  if (allowed) {
    EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
    EXPECT_EQ(before_policy.load(), SCHED_FIFO) << "a thread that existed before the call";
    EXPECT_EQ(created_policy, SCHED_FIFO) << "a thread created after the call";
    set_process_realtime_priority(0);
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  } else {
    EXPECT_EQ(created_policy, SCHED_OTHER);
    EXPECT_LT(rt.rlim_cur, 10u) << "refused although RLIMIT_RTPRIO allows it";
  }
}

}  // namespace
}  // namespace harc
