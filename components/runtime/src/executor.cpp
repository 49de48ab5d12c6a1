#include <harc/runtime/executor.hpp>

#include <algorithm>

namespace harc {

namespace {
/// Names the running thread while callbacks run (cleared on every exit path).
class RunnerMark {
 public:
  explicit RunnerMark(std::atomic<std::thread::id>& runner) : runner_(runner) {
    runner_.store(std::this_thread::get_id());
  }
  ~RunnerMark() { runner_.store(std::thread::id()); }
  RunnerMark(const RunnerMark&) = delete;
  RunnerMark& operator=(const RunnerMark&) = delete;

 private:
  std::atomic<std::thread::id>& runner_;
};
}  // namespace

Executor::Executor() = default;

Executor::~Executor() { stop(); }

void Executor::post(std::function<void()> work) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return;
    queue_.push_back(std::move(work));
    has_work_.store(true, std::memory_order_release);
    // A spinning executor polls has_work_: the futex wake-up is needed only when it blocks.
    if (blocked_ == 0) return;
  }
  cv_.notify_one();
}

bool Executor::run_if_idle(const std::function<void()>& work) {
  if (!run_if_idle_allowed_.load(std::memory_order_acquire)) return false;
  // A callback of this executor that publishes may be delivered to, on its own thread.
  if (runner_.load() == std::this_thread::get_id()) return false;
  std::unique_lock<std::mutex> running(running_, std::try_to_lock);
  if (!running.owns_lock()) return false;
  if (stop_) return true;  // stopped: the work is dropped, as post() would drop it
  const RunnerMark mark(runner_);
  const auto start = std::chrono::steady_clock::now();
  work();
  record(std::chrono::steady_clock::now() - start);
  return true;
}

int Executor::add_timer(const Clock& clock, Duration period, std::function<void()> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int id = next_timer_id_++;
  timers_[id] = TimerEntry{&clock, period, clock.now() + period, std::move(callback)};
  cv_.notify_one();
  return id;
}

void Executor::cancel_timer(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  timers_.erase(id);
}

void Executor::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
  }
  cv_.notify_all();
}

void Executor::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
    timers_.clear();
  }
  cv_.notify_all();
}

void Executor::record(std::chrono::steady_clock::duration took) {
  const double ms = std::chrono::duration<double, std::milli>(took).count();
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++callbacks_;
  ++window_count_;
  window_sum_ms_ += ms;
  window_max_ms_ = std::max(window_max_ms_, ms);
}

Executor::Stats Executor::take_stats() {
  Stats s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.queue_depth = queue_.size();
  }
  std::lock_guard<std::mutex> lock(stats_mutex_);
  s.callbacks = callbacks_;
  s.callback_mean_ms = window_count_ ? window_sum_ms_ / static_cast<double>(window_count_) : 0.0;
  s.callback_max_ms = window_max_ms_;
  window_count_ = 0;
  window_sum_ms_ = 0.0;
  window_max_ms_ = 0.0;
  return s;
}

size_t Executor::run_ready() {
  std::lock_guard<std::mutex> running(running_);
  const RunnerMark mark(runner_);
  std::deque<std::function<void()>> work;
  std::vector<std::pair<int, std::function<void()>>> due;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return 0;
    work.swap(queue_);
    has_work_.store(false, std::memory_order_relaxed);
    for (auto& [id, t] : timers_) {
      const Time now = t.clock->now();
      if (now >= t.next) {
        // Skip missed periods rather than replaying them in a burst.
        while (t.next <= now) t.next += t.period;
        due.emplace_back(id, t.callback);
      }
    }
  }
  size_t n = 0;
  auto run = [&](const std::function<void()>& fn) {
    const auto start = std::chrono::steady_clock::now();
    fn();
    record(std::chrono::steady_clock::now() - start);
    ++n;
  };
  for (auto& fn : work) {
    if (stop_) break;
    run(fn);
  }
  for (auto& [id, fn] : due) {
    if (stop_) break;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (timers_.count(id) == 0) continue;  // cancelled by an earlier callback
    }
    run(fn);
  }
  return n;
}

size_t Executor::spin_some() { return run_ready(); }

std::chrono::steady_clock::duration Executor::time_to_next_timer_locked() const {
  auto best = std::chrono::steady_clock::duration::max();
  for (const auto& [id, t] : timers_) {
    if (t.clock->type() == ClockType::kSimulated) continue;  // woken by the clock instead
    const Duration left = t.next - t.clock->now();
    best = std::min(best, std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::max(left, Duration::zero())));
  }
  return best;
}

void Executor::spin_for_work(Duration max_wait) {
  using Steady = std::chrono::steady_clock;
  Steady::duration budget = std::min<Steady::duration>(spin_budget_, max_wait);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    budget = std::min(budget, time_to_next_timer_locked());
  }
  const auto until = Steady::now() + budget;
  while (!has_work_.load(std::memory_order_acquire) && !stop_ && Steady::now() < until) {
    std::this_thread::yield();  // a loaded machine's other threads still get the core
  }
}

size_t Executor::spin_once(Duration max_wait) {
  // Spin only right after work (a burst is likely to continue); an idle executor blocks.
  if (spin_budget_.count() > 0 && ran_work_.load(std::memory_order_relaxed)) {
    spin_for_work(max_wait);
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    auto wait = std::min(std::chrono::duration_cast<std::chrono::steady_clock::duration>(max_wait),
                         time_to_next_timer_locked());
    bool due = false;
    for (const auto& [id, t] : timers_) due = due || t.clock->now() >= t.next;
    if (queue_.empty() && !due && !woken_ && !stop_ &&
        wait > std::chrono::steady_clock::duration::zero()) {
      ++blocked_;
      cv_.wait_for(lock, wait, [this] { return !queue_.empty() || woken_ || stop_; });
      --blocked_;
    }
    woken_ = false;
  }
  const size_t ran = run_ready();
  ran_work_.store(ran > 0, std::memory_order_relaxed);
  return ran;
}

void Executor::spin() {
  while (!stop_) spin_once(100ms);
}

}  // namespace harc
