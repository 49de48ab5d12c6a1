#include "harc/launch/supervisor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <mutex>
#include <thread>

namespace harc::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::UnorderedElementsAre;
using Clock = std::chrono::steady_clock;

TEST(Respawn, DelayDoublesUpToTheCap) {
  Respawn r;
  r.backoff_ms = 100;
  r.backoff_max_ms = 500;
  EXPECT_EQ(respawn_delay_ms(r, 1), 100);
  EXPECT_EQ(respawn_delay_ms(r, 2), 200);
  EXPECT_EQ(respawn_delay_ms(r, 3), 400);
  EXPECT_EQ(respawn_delay_ms(r, 4), 500);
  EXPECT_EQ(respawn_delay_ms(r, 60), 500);  // no overflow on long runs
}

TEST(Respawn, PolicyAndLimit) {
  Respawn r;
  r.max_restarts = 2;
  r.policy = RespawnPolicy::kOnFailure;
  EXPECT_TRUE(should_respawn(r, 0, true));
  EXPECT_FALSE(should_respawn(r, 0, false));
  EXPECT_FALSE(should_respawn(r, 2, true));
  r.policy = RespawnPolicy::kAlways;
  EXPECT_TRUE(should_respawn(r, 1, false));
  r.policy = RespawnPolicy::kNever;
  EXPECT_FALSE(should_respawn(r, 0, true));
}

// Collects what the supervisor reports, thread-safely (lines arrive on run()'s thread while
// the test may read from another).
struct Recorder {
  std::mutex m;
  std::vector<std::string> lines;
  std::vector<Event> events;
  std::vector<std::pair<Event, Clock::time_point>> timed;

  SupervisorOptions options() {
    SupervisorOptions o;
    o.on_line = [this](const std::string& p, bool is_stderr, const std::string& l) {
      std::lock_guard<std::mutex> g(m);
      lines.push_back("[" + p + (is_stderr ? "!" : "") + "] " + l);
    };
    o.on_event = [this](const Event& e) {
      std::lock_guard<std::mutex> g(m);
      events.push_back(e);
      timed.emplace_back(e, Clock::now());
    };
    return o;
  }
  int count(EventKind kind, const std::string& process) {
    std::lock_guard<std::mutex> g(m);
    int n = 0;
    for (const auto& e : events) n += (e.kind == kind && e.process == process);
    return n;
  }
  bool has_line(const std::string& l) {
    std::lock_guard<std::mutex> g(m);
    return std::find(lines.begin(), lines.end(), l) != lines.end();
  }
};

ChildSpec sh(const std::string& name, const std::string& script) {
  ChildSpec c;
  c.name = name;
  c.argv = {"/bin/sh", "-c", script};
  return c;
}

// Waits (bounded) for a condition while run() works on another thread.
template <class F>
bool eventually(F f, std::chrono::seconds limit = std::chrono::seconds(20)) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return f();
}

TEST(Supervisor, PrefixesEachLineAndKeepsStreamsApart) {
  Recorder rec;
  auto a = sh("alpha", "echo one; echo two >&2; printf 'no newline'");
  a.env["HARC_TEST_VALUE"] = "from-env";
  auto b = sh("beta", "echo \"$HARC_TEST_VALUE\"");
  b.env["HARC_TEST_VALUE"] = "beta-env";
  Supervisor s({a, b}, rec.options());
  EXPECT_EQ(s.run(), 0);
  EXPECT_TRUE(rec.has_line("[alpha] one"));
  EXPECT_TRUE(rec.has_line("[alpha!] two"));
  EXPECT_TRUE(rec.has_line("[alpha] no newline"));  // a partial last line is not lost
  EXPECT_TRUE(rec.has_line("[beta] beta-env"));
}

TEST(Supervisor, RespawnsACrashingChildWithBackoffThenGivesUp) {
  Recorder rec;
  auto c = sh("crasher", "echo run; exit 3");
  c.respawn.policy = RespawnPolicy::kOnFailure;
  c.respawn.max_restarts = 3;
  c.respawn.backoff_ms = 50;
  c.respawn.backoff_max_ms = 120;
  Supervisor s({c}, rec.options());
  EXPECT_EQ(s.run(), 1);                                    // it never succeeded
  EXPECT_EQ(rec.count(EventKind::kStarted, "crasher"), 4);  // first start + 3 restarts
  EXPECT_EQ(rec.count(EventKind::kExited, "crasher"), 4);
  EXPECT_EQ(rec.count(EventKind::kGaveUp, "crasher"), 1);
  EXPECT_EQ(s.restarts().at("crasher"), 3);
  // Each restart waited at least its backoff (a lower bound holds on any machine).
  std::vector<int> delays;
  Clock::time_point exited{};
  for (const auto& [e, t] : rec.timed) {
    if (e.kind == EventKind::kExited) {
      EXPECT_EQ(e.exit_code, 3);
      exited = t;
    }
    if (e.kind == EventKind::kRestartScheduled) delays.push_back(e.delay_ms);
    if (e.kind == EventKind::kStarted && exited != Clock::time_point{}) {
      EXPECT_GE(t - exited, std::chrono::milliseconds(50));
    }
  }
  EXPECT_THAT(delays, ElementsAre(50, 100, 120));
}

TEST(Supervisor, CleanExitIsNotRespawnedOnFailurePolicy) {
  Recorder rec;
  auto c = sh("ok", "exit 0");
  c.respawn.policy = RespawnPolicy::kOnFailure;
  Supervisor s({c}, rec.options());
  EXPECT_EQ(s.run(), 0);
  EXPECT_EQ(rec.count(EventKind::kStarted, "ok"), 1);
}

TEST(Supervisor, MissingProgramIsReportedAndNotRetried) {
  Recorder rec;
  ChildSpec c;
  c.name = "ghost";
  c.argv = {"/nonexistent/harc-no-such-program"};
  c.respawn.policy = RespawnPolicy::kAlways;
  Supervisor s({c}, rec.options());
  EXPECT_EQ(s.run(), 1);
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_EQ(rec.events[0].kind, EventKind::kSpawnFailed);
  EXPECT_THAT(rec.events[0].detail, HasSubstr("No such file"));
}

TEST(Supervisor, AFloodingChildStillStopsPromptlyAndItsLinesAreRateLimited) {
  Recorder rec;
  auto opts = rec.options();
  opts.lines_per_second = 100;
  opts.line_burst = 50;
  Supervisor s({sh("flood", "exec yes")}, opts);
  int rc = -1;
  const auto start = Clock::now();
  std::thread t([&] { rc = s.run(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto asked = Clock::now();
  s.request_stop(SIGINT);
  t.join();
  const auto stopped = Clock::now();
  EXPECT_EQ(rc, 0);
  // Behavioural bound with margin for a loaded machine; before, run() never returned.
  EXPECT_LT(stopped - asked, std::chrono::seconds(1));
  std::lock_guard<std::mutex> g(rec.m);
  std::size_t y = 0, notes = 0;
  for (const auto& l : rec.lines) {
    if (l == "[flood] y") ++y;
    if (l.find("output lines suppressed (more than 100 lines/s)") != std::string::npos) ++notes;
  }
  const double elapsed = std::chrono::duration<double>(stopped - start).count();
  EXPECT_GE(y, 50u);                                          // the burst got through
  EXPECT_LE(static_cast<double>(y), 50 + 100 * elapsed + 1);  // then 100/s at most
  EXPECT_GE(notes, 1u);  // what was dropped is counted, not silent ...
  EXPECT_LE(static_cast<double>(notes), elapsed + 2);  // ... in a note at most once a second
}

TEST(Supervisor, AnOverlongLineIsCutAndSaysSo) {
  Recorder rec;
  auto opts = rec.options();
  opts.max_line_bytes = 1000;
  Supervisor s({sh("long", "head -c 300000 /dev/zero | tr '\\0' a; echo; echo after")}, opts);
  EXPECT_EQ(s.run(), 0);
  EXPECT_TRUE(rec.has_line("[long] " + std::string(1000, 'a') + " [line cut at 1000 bytes]"));
  EXPECT_TRUE(rec.has_line("[long] after"));
  EXPECT_EQ(rec.lines.size(), 2u);
}

/// Children that take `exit_delay` to exit after SIGINT; they print "ready" once trapped.
std::vector<ChildSpec> slow_stoppers(const std::vector<std::string>& names,
                                     const char* exit_delay) {
  std::vector<ChildSpec> kids;
  for (const auto& n : names) {
    kids.push_back(sh(n, "trap 'echo stopping " + n + "; sleep " + exit_delay +
                             "; exit 0' INT; echo ready; while :; do sleep 0.02; done"));
  }
  return kids;
}

struct StopRun {
  std::vector<Event> events;
  std::vector<std::string> lines;
};

/// Runs `kids` until each printed "ready", stops them with SIGINT, returns what it reported.
StopRun stop_run(std::vector<ChildSpec> kids, int* rc) {
  Recorder rec;
  std::vector<std::string> names;
  for (const auto& k : kids) names.push_back(k.name);
  Supervisor s(std::move(kids), rec.options());
  std::thread t([&] { *rc = s.run(); });
  EXPECT_TRUE(eventually([&] {
    return std::all_of(names.begin(), names.end(),
                       [&](const std::string& n) { return rec.has_line("[" + n + "] ready"); });
  }));
  s.request_stop(SIGINT);
  t.join();
  std::lock_guard<std::mutex> g(rec.m);
  return {rec.events, rec.lines};
}

TEST(Supervisor, StopSignalsEveryChildAtOnceInReverseStartOrder) {
  int rc = -1;
  // Each child needs 0.3 s to exit: signalled one after the other, the first exit would
  // come before the second signal.
  const auto run = stop_run(slow_stoppers({"first", "second", "third"}, "0.3"), &rc);
  EXPECT_EQ(rc, 0);
  const auto& events = run.events;
  std::vector<std::string> stopping, exits;
  for (const auto& e : events) {
    if (e.kind == EventKind::kStopping) {
      EXPECT_EQ(e.signal, SIGINT);
      EXPECT_TRUE(exits.empty()) << e.process << " was signalled after an exit";
      stopping.push_back(e.process);
    }
    if (e.kind == EventKind::kExited) exits.push_back(e.process);
  }
  EXPECT_THAT(stopping, ElementsAre("third", "second", "first"));
  EXPECT_THAT(exits, UnorderedElementsAre("third", "second", "first"));
  // Output written while stopping still arrives.
  EXPECT_NE(std::find(run.lines.begin(), run.lines.end(), "[second] stopping second"),
            run.lines.end());
}

TEST(Supervisor, StopAfterWaitsForTheNamedChildrenToExit) {
  auto kids = slow_stoppers({"bridge", "sim", "planner"}, "0.2");
  kids[0].stop_after = {"planner"};  // the bridge outlives what commands it
  int rc = -1;
  const auto events = stop_run(std::move(kids), &rc).events;
  EXPECT_EQ(rc, 0);
  std::vector<std::string> order;  // "+name" signalled, "-name" exited
  for (const auto& e : events) {
    if (e.kind == EventKind::kStopping) order.push_back("+" + e.process);
    if (e.kind == EventKind::kExited) order.push_back("-" + e.process);
  }
  const auto at = [&](const std::string& x) {
    return std::find(order.begin(), order.end(), x) - order.begin();
  };
  ASSERT_EQ(order.size(), 6u);
  EXPECT_LT(at("-planner"), at("+bridge"));
  EXPECT_LT(at("+sim"), at("-planner"));  // sim did not wait
  EXPECT_LT(at("+planner"), at("-sim"));
}

TEST(Supervisor, ChildIgnoringTheSignalIsKilledAfterItsTimeout) {
  Recorder rec;
  auto c = sh("stubborn", "trap '' TERM; echo ready; while :; do sleep 0.02; done");
  c.stop_timeout_s = 0.3;
  Supervisor s({c}, rec.options());
  std::thread t([&] { s.run(); });
  ASSERT_TRUE(eventually([&] { return rec.has_line("[stubborn] ready"); }));
  s.request_stop(SIGTERM);
  t.join();
  EXPECT_EQ(rec.count(EventKind::kKilled, "stubborn"), 1);
  std::lock_guard<std::mutex> g(rec.m);
  EXPECT_EQ(rec.events.back().kind, EventKind::kExited);
  EXPECT_EQ(rec.events.back().signal, SIGKILL);
}

TEST(Supervisor, StopCancelsAPendingRestart) {
  Recorder rec;
  auto c = sh("flaky", "exit 1");
  c.respawn.policy = RespawnPolicy::kOnFailure;
  c.respawn.max_restarts = 100;
  c.respawn.backoff_ms = 60000;  // would wait a minute
  c.respawn.backoff_max_ms = 60000;
  Supervisor s({c}, rec.options());
  std::thread t([&] { s.run(); });
  ASSERT_TRUE(eventually([&] { return rec.count(EventKind::kRestartScheduled, "flaky") == 1; }));
  s.request_stop(SIGTERM);
  t.join();  // returns without waiting for the backoff
  EXPECT_EQ(rec.count(EventKind::kStarted, "flaky"), 1);
}

// A child must start with no signal blocked and none ignored, whatever the supervising
// thread had: exec keeps both, and a child that inherited a blocked or ignored SIGINT
// cannot be stopped by it. The child reports its own state from /proc.
TEST(Supervisor, ChildStartsWithNoSignalBlockedOrIgnored) {
  sigset_t block, previous;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGUSR1);
  ASSERT_EQ(pthread_sigmask(SIG_BLOCK, &block, &previous), 0);
  struct sigaction ignore {
  }, old_quit{}, old_hup{};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGQUIT, &ignore, &old_quit);  // as a shell's background job has it
  sigaction(SIGHUP, &ignore, &old_hup);
  Recorder rec;
  ChildSpec c;
  c.name = "status";
  c.argv = {"grep", "-E", "^Sig(Blk|Ign):", "/proc/self/status"};
  Supervisor s({c}, rec.options());
  const int rc = s.run();
  sigaction(SIGQUIT, &old_quit, nullptr);
  sigaction(SIGHUP, &old_hup, nullptr);
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  EXPECT_EQ(rc, 0);
  EXPECT_TRUE(rec.has_line("[status] SigBlk:\t0000000000000000"))
      << ::testing::PrintToString(rec.lines);
  EXPECT_TRUE(rec.has_line("[status] SigIgn:\t0000000000000000"))
      << ::testing::PrintToString(rec.lines);
}

TEST(Supervisor, DescribeReadsLikeALogLine) {
  Event e{EventKind::kRestartScheduled, "walker", 12, -1, 0, 2, 400, {}};
  EXPECT_EQ(describe(e, 5), "walker: restart 2/5 in 400 ms");
  e = {EventKind::kExited, "walker", 12, 3, 0, 0, 0, {}};
  EXPECT_EQ(describe(e, 5), "walker exited with code 3");
}

}  // namespace
}  // namespace harc::launch
