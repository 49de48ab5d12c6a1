// Real processes through the `harc` executable.
#include "child_process.hpp"

#include <gtest/gtest.h>

#include <string>

namespace harc::test {
namespace {

std::string domain(int offset) { return std::to_string(150 + (getpid() + offset) % 50); }

TEST(RuntimeProcesses, TwoProcessesOnLoopbackSeeEachOther) {
  const std::string d = domain(0);
  ChildProcess talker(
      {HARC_BINARY, "run", "demo_talker", "-p", "demo_talker.rate_hz:=20", "--domain", d});
  ChildProcess listener({HARC_BINARY, "run", "demo_listener", "--domain", d});
  EXPECT_TRUE(listener.wait_for_output("I heard: [Hello World:", std::chrono::seconds(15)))
      << listener.output();
  listener.signal(SIGINT);
  talker.signal(SIGINT);
  EXPECT_EQ(listener.wait_exit(std::chrono::seconds(5)), 0);
  EXPECT_EQ(talker.wait_exit(std::chrono::seconds(5)), 0);
}

TEST(RuntimeProcesses, DifferentDomainsDoNotSeeEachOther) {
  ChildProcess talker(
      {HARC_BINARY, "run", "demo_talker", "-p", "demo_talker.rate_hz:=20", "--domain", domain(1)});
  ChildProcess listener({HARC_BINARY, "run", "demo_listener", "--domain", domain(2)});
  ASSERT_TRUE(talker.wait_for_output("Publishing: 'Hello World: 40'", std::chrono::seconds(15)))
      << talker.output();
  EXPECT_EQ(listener.output().find("I heard"), std::string::npos) << listener.output();
}

TEST(RuntimeProcesses, DomainFromEnvironment) {
  const std::string d = domain(3);
  ChildProcess talker({HARC_BINARY, "run", "demo_talker", "-p", "demo_talker.rate_hz:=20"},
                      {"HARC_DOMAIN_ID=" + d});
  ChildProcess listener({HARC_BINARY, "run", "demo_listener", "--domain", d});
  EXPECT_TRUE(listener.wait_for_output("I heard", std::chrono::seconds(15))) << listener.output();
}

// Publishers, subscriptions, timers and (parameter) services in one process; SIGINT must
// stop it cleanly within a second, every time.
TEST(RuntimeProcesses, SigintStopsCleanlyWithinOneSecondRepeatedly) {
  for (int round = 0; round < 5; ++round) {
    ChildProcess p({HARC_BINARY, "run", "demo_talker", "demo_listener", "-p",
                    "demo_talker.rate_hz:=100", "--domain", domain(4)});
    ASSERT_TRUE(p.wait_for_output("I heard", std::chrono::seconds(15))) << p.output();
    const auto start = std::chrono::steady_clock::now();
    p.signal(round % 2 ? SIGTERM : SIGINT);
    const auto code = p.wait_exit(std::chrono::seconds(5));
    const auto took = std::chrono::steady_clock::now() - start;
    ASSERT_TRUE(code.has_value()) << "no exit within 5 s: " << p.output();
    EXPECT_EQ(*code, 0) << p.output();
    EXPECT_LT(took, std::chrono::seconds(1)) << "round " << round;
  }
}

TEST(RuntimeProcesses, ConfigurationErrorsExitWithStatusTwoAndOneLine) {
  char path[] = "/tmp/harc_bad_XXXXXX.yaml";
  const int fd = mkstemps(path, 5);
  ASSERT_GE(fd, 0);
  const std::string bad = "demo_talker:\n  rate_hz: [1,\n";
  ASSERT_EQ(write(fd, bad.data(), bad.size()), static_cast<ssize_t>(bad.size()));
  close(fd);
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"demo_talker", "--params", path}, std::string(path) + ":"},
      {{"demo_talkr"}, "unknown component 'demo_talkr' (did you mean: demo_talker?)"},
      {{"demo_talker", "-p", "demo_talker.rate:=3"},
       "component 'demo_talker': unknown parameter 'rate'"},
      {{"demo_talker", "-p", "demo_talker.rate_hz:=fast"},
       "parameter 'rate_hz': expected double, got 'fast'"},
      {{"demo_talker", "-p", "demo_talker.rate_hz:=1e9"},
       "parameter 'rate_hz': value 1000000000.0 out of range"},
      {{"demo_talker", "-p", "nosuch.x:=1"}, "unknown component 'nosuch'"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv = {HARC_BINARY, "run"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    argv.insert(argv.end(), {"--domain", domain(5)});
    ChildProcess p(argv);
    EXPECT_EQ(p.wait_exit(std::chrono::seconds(10)), 2) << p.output();
    const std::string out = p.output();
    EXPECT_NE(out.find(c.expect), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
}

}  // namespace
}  // namespace harc::test
