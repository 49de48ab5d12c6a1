#include <harc/runtime/executor.hpp>

#include <gtest/gtest.h>

#include <time.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace harc {
namespace {

TEST(Executor, RunsPostedWorkInOrder) {
  Executor e;
  std::vector<int> seen;
  for (int i = 0; i < 5; ++i) e.post([&, i] { seen.push_back(i); });
  EXPECT_EQ(e.spin_some(), 5u);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(e.spin_some(), 0u);
}

TEST(Executor, CallbacksNeverOverlapAcrossSpinningThreads) {
  Executor e;
  std::atomic<int> inside{0};
  std::atomic<int> overlaps{0};
  std::atomic<int> done{0};
  for (int i = 0; i < 2000; ++i) {
    e.post([&] {
      if (inside.fetch_add(1) != 0) overlaps++;
      std::this_thread::yield();
      inside.fetch_sub(1);
      done++;
    });
  }
  std::thread a([&] {
    while (done < 2000) e.spin_once(1ms);
  });
  std::thread b([&] {
    while (done < 2000) e.spin_once(1ms);
  });
  a.join();
  b.join();
  EXPECT_EQ(done.load(), 2000);
  EXPECT_EQ(overlaps.load(), 0);
}

TEST(Executor, SimulatedTimerFiresOncePerPeriodOfSimTime) {
  SimClock clock;
  Executor e;
  int fired = 0;
  e.add_timer(clock, 100ms, [&] { ++fired; });
  for (int step = 1; step <= 100; ++step) {  // 10 ms steps over 1 s
    clock.set(Time(step * 10'000'000LL));
    e.spin_some();
  }
  EXPECT_EQ(fired, 10);
  clock.set(Time(5'000'000'000LL));  // a jump of 4 s fires once, not 40 times
  e.spin_some();
  EXPECT_EQ(fired, 11);
}

TEST(Executor, CancelledTimerDoesNotFireAndStopDropsWork) {
  SimClock clock;
  Executor e;
  int fired = 0;
  const int id = e.add_timer(clock, 10ms, [&] { ++fired; });
  e.cancel_timer(id);
  clock.set(Time(1'000'000'000LL));
  e.spin_some();
  EXPECT_EQ(fired, 0);
  e.post([&] { ++fired; });
  e.stop();
  EXPECT_EQ(e.spin_some(), 0u);
  EXPECT_EQ(fired, 0);
}

TEST(Executor, StatsCountCallbacks) {
  Executor e;
  for (int i = 0; i < 3; ++i) e.post([] {});
  e.spin_some();
  const auto s = e.take_stats();
  EXPECT_EQ(s.callbacks, 3u);
  EXPECT_GE(s.callback_max_ms, 0.0);
}

TEST(Executor, RunIfIdleRunsHereWhenNothingElseRuns) {
  Executor e;
  std::thread::id ran_on;
  EXPECT_FALSE(e.run_if_idle([&] { ran_on = std::this_thread::get_id(); })) << "not allowed yet";
  EXPECT_EQ(ran_on, std::thread::id());
  e.allow_run_if_idle();
  EXPECT_TRUE(e.run_if_idle([&] { ran_on = std::this_thread::get_id(); }));
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  EXPECT_EQ(e.take_stats().callbacks, 1u);
}

TEST(Executor, RunIfIdleRefusesWhileACallbackRuns) {
  Executor e;
  e.allow_run_if_idle();
  std::atomic<bool> inside{false}, release{false};
  e.post([&] {
    inside = true;
    while (!release) std::this_thread::yield();
  });
  std::thread spinner([&] { e.spin_some(); });
  while (!inside) std::this_thread::yield();
  bool ran = false;
  EXPECT_FALSE(e.run_if_idle([&] { ran = true; }));  // must not wait, must not overlap
  EXPECT_FALSE(ran);
  release = true;
  spinner.join();
  EXPECT_TRUE(e.run_if_idle([&] { ran = true; }));
  EXPECT_TRUE(ran);
}

TEST(Executor, RunIfIdleFromInsideOwnCallbackRefuses) {
  // A callback that publishes can be delivered to on its own thread: that must queue.
  Executor e;
  e.allow_run_if_idle();
  bool nested_ran = false, refused = false;
  e.post([&] { refused = !e.run_if_idle([&] { nested_ran = true; }); });
  e.spin_some();
  EXPECT_TRUE(refused);
  EXPECT_FALSE(nested_ran);
  EXPECT_TRUE(e.run_if_idle([&] { refused = !e.run_if_idle([] {}); }));
  EXPECT_TRUE(refused);
}

TEST(Executor, RunIfIdleNeverOverlapsWithTheSpinningThread) {
  Executor e;
  e.allow_run_if_idle();
  std::atomic<int> inside{0}, overlaps{0}, done{0};
  auto body = [&] {
    if (inside.fetch_add(1) != 0) overlaps++;
    std::this_thread::yield();
    inside.fetch_sub(1);
    done++;
  };
  for (int i = 0; i < 1000; ++i) e.post(body);
  std::thread spinner([&] {
    while (done < 2000) e.spin_once(1ms);
  });
  int inline_runs = 0;
  // While the spinner works through the posted bodies, inline attempts fail or slip in
  // between two of its callbacks; once it is idle they all succeed.
  while (inline_runs < 1000) {
    if (e.run_if_idle(body)) ++inline_runs;
    else std::this_thread::yield();
  }
  spinner.join();
  EXPECT_EQ(overlaps.load(), 0);
}

// Spin-then-block (issue 18): the spin follows work and never runs while the executor idles.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

TEST(Executor, IdleExecutorBlocksInsteadOfSpinning) {
  Executor e;
  e.set_spin_budget(std::chrono::microseconds(1000));  // the largest budget Context allows
  std::atomic<double> cpu_at_first{-1}, cpu_at_second{-1};
  std::thread spinner([&] { e.spin(); });
  e.post([&] { cpu_at_first = thread_cpu_ms(); });
  std::this_thread::sleep_for(500ms);  // idle: one budget of spin, then blocked
  e.post([&] { cpu_at_second = thread_cpu_ms(); });
  const auto t0 = std::chrono::steady_clock::now();
  while (cpu_at_second < 0 && std::chrono::steady_clock::now() - t0 < 5s)
    std::this_thread::sleep_for(1ms);
  e.stop();
  spinner.join();
  ASSERT_GE(cpu_at_first.load(), 0);
  ASSERT_GE(cpu_at_second.load(), 0);
  // A continuous spinner would burn most of the 500 ms (at least ~70 ms even with 7 threads
  // sharing the core); spinning once after the work costs at most its 1 ms budget.
  EXPECT_LT(cpu_at_second - cpu_at_first, 25.0);
}

// post() skips the wake-up while the executor spins: work posted during the spin, and after it
// ended and the thread blocked, must both run at once (a lost wake-up would wait 10 s here).
TEST(Executor, WorkPostedDuringOrAfterTheSpinIsNeverMissed) {
  for (const auto delay : {0us, 20us, 5000us}) {
    Executor e;
    e.set_spin_budget(std::chrono::microseconds(50));
    e.post([] {});
    ASSERT_EQ(e.spin_once(0ms), 1u);  // ran work: the next spin_once spins first
    std::atomic<bool> ran{false};
    std::thread poster([&] {
      std::this_thread::sleep_for(delay);
      e.post([&] { ran = true; });
    });
    const auto t0 = std::chrono::steady_clock::now();
    while (!ran) e.spin_once(10s);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s) << "delay " << delay.count() << " us";
    poster.join();
  }
}

TEST(Executor, ZeroSpinBudgetBlocksAtOnce) {
  Executor e;
  e.set_spin_budget(std::chrono::microseconds(0));
  EXPECT_EQ(e.spin_budget().count(), 0);
  e.post([] {});
  EXPECT_EQ(e.spin_once(0ms), 1u);
  std::atomic<bool> ran{false};
  std::thread poster([&] {
    std::this_thread::sleep_for(5ms);
    e.post([&] { ran = true; });
  });
  while (!ran) e.spin_once(10s);
  poster.join();
}

}  // namespace
}  // namespace harc
