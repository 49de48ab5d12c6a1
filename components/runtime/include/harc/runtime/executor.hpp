#pragma once
// A component's executor: a queue of work and a set of timers, run by one thread at a time,
// so that a component's callbacks never run concurrently. DDS listener threads post() work
// here; a subscription that opted in may instead run_if_idle() on the delivering thread,
// still one callback at a time. Tests drive it deterministically with spin_some().
//
// Waiting may be spin-then-block (off by default, kDefaultSpinBudget): right after a spin_once()
// that ran work, the thread polls for new work for up to spin_budget() (yielding the CPU between
// polls) before it blocks on the condition variable, so a burst of samples is handed over without a
// futex wake-up per sample and post() skips notify_one() while the thread is not blocked. An idle
// executor blocks at once: the spin follows work, never runs continuously (its cost is at most one
// budget per wake-up). The spin ends early at the next timer's due time, so it delays no timer.

#include <harc/runtime/clock.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

namespace harc {

class Executor {
 public:
  /// Statistics for /harc/health.
  struct Stats {
    uint64_t callbacks = 0;
    double callback_mean_ms = 0.0;  ///< since the last take_stats()
    double callback_max_ms = 0.0;
    uint64_t queue_depth = 0;
  };

  /// The spin budget to enable (ContextOptions::executor_spin, $HARC_EXECUTOR_SPIN_US) for a
  /// consumer of back-to-back bursts; pubsub_bench --spin-compare measures it as `harc-spin`.
  static constexpr std::chrono::microseconds kSpinBudget{30};
  /// Off by default: measured (docs/benchmarks.md, "#18 latency"; loaded 2-core machine) no
  /// gain at 1 kHz, where the next sample is 1 ms away, and 3x the hand-over drops at 10 and
  /// 30 kHz, where the spinning thread takes CPU the DDS receive thread needs.
  static constexpr std::chrono::microseconds kDefaultSpinBudget{0};

  Executor();
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Queues work to run on the executor's thread. Thread-safe; never blocks on callbacks.
  void post(std::function<void()> work);

  /// Runs `work` on the calling thread if no callback of this executor is running (never
  /// waits for one), under the same one-at-a-time guarantee as the executor's own thread.
  /// Returns false, having run nothing, when the executor is busy or allow_run_if_idle()
  /// has not been called yet; the caller then post()s. An exception from `work` propagates.
  bool run_if_idle(const std::function<void()>& work);
  /// Lets run_if_idle() run work from now on. The container calls it once the component
  /// is constructed and activated: before that, a listener thread must not run callbacks
  /// of a half-built component.
  void allow_run_if_idle() { run_if_idle_allowed_.store(true, std::memory_order_release); }

  /// Adds a periodic timer on `clock` (which must outlive the timer); first due one period
  /// after now. Missed periods are skipped, not replayed (as rclcpp does). Returns its id.
  int add_timer(const Clock& clock, Duration period, std::function<void()> callback);
  void cancel_timer(int id);

  /// Runs all work queued so far and every timer now due, without waiting. Returns the
  /// number of callbacks run.
  size_t spin_some();
  /// Waits up to `max_wait` for work or a due timer, then runs what is ready.
  size_t spin_once(Duration max_wait);
  /// Runs until stop() is called.
  void spin();
  void stop();
  bool stopped() const { return stop_.load(); }
  /// Wakes a waiting spin (a simulated clock moved, or stop requested).
  void wake();
  /// How long spin_once() polls for new work after running some, before blocking; 0: block
  /// at once. Set before spinning starts (the container sets ContextOptions::executor_spin).
  void set_spin_budget(std::chrono::microseconds budget) { spin_budget_ = budget; }
  std::chrono::microseconds spin_budget() const { return spin_budget_; }

  Stats take_stats();

 private:
  struct TimerEntry {
    const Clock* clock;
    Duration period;
    Time next;
    std::function<void()> callback;
  };
  size_t run_ready();
  void record(std::chrono::steady_clock::duration took);
  std::chrono::steady_clock::duration time_to_next_timer_locked() const;
  void spin_for_work(Duration max_wait);

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;
  std::map<int, TimerEntry> timers_;
  int next_timer_id_ = 0;
  std::atomic<bool> stop_{false};
  bool woken_ = false;
  int blocked_ = 0;                    // threads waiting on cv_ (post() must notify)
  std::atomic<bool> has_work_{false};  // queue_ is not empty (polled without the mutex)
  std::atomic<bool> ran_work_{false};  // the last spin_once() ran callbacks: spin next time
  std::chrono::microseconds spin_budget_ = kDefaultSpinBudget;
  std::mutex running_;                     // held while callbacks run: one thread at a time
  std::atomic<std::thread::id> runner_{};  // the thread holding running_ (re-entry check)
  std::atomic<bool> run_if_idle_allowed_{false};
  std::mutex stats_mutex_;
  uint64_t callbacks_ = 0;
  uint64_t window_count_ = 0;
  double window_sum_ms_ = 0.0;
  double window_max_ms_ = 0.0;
};

}  // namespace harc
