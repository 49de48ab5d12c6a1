#include <harc/base/check.hpp>
#include <harc/runtime/clock.hpp>

#include <algorithm>

namespace harc {

ClockType parse_clock_type(const std::string& text) {
  if (text == "steady") return ClockType::kSteady;
  if (text == "system") return ClockType::kSystem;
  if (text == "sim" || text == "simulated") return ClockType::kSimulated;
  throw ConfigError("clock: expected 'steady', 'system' or 'sim', got '" + text + "'");
}

const char* to_string(ClockType type) {
  switch (type) {
    case ClockType::kSteady: return "steady";
    case ClockType::kSystem: return "system";
    case ClockType::kSimulated: return "sim";
  }
  return "?";
}

Time SteadyClock::now() const {
  return Time(
      std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

Time SystemClock::now() const {
  return Time(
      std::chrono::duration_cast<Duration>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

Time SimClock::now() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_;
}

void SimClock::set(Time t) {
  std::vector<std::function<void()>> to_call;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    now_ = t;
    for (auto& [id, fn] : observers_) to_call.push_back(fn);
  }
  for (auto& fn : to_call) fn();
}

int SimClock::add_observer(std::function<void()> on_change) {
  std::lock_guard<std::mutex> lock(mutex_);
  observers_.emplace_back(next_id_, std::move(on_change));
  return next_id_++;
}

void SimClock::remove_observer(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  observers_.erase(std::remove_if(observers_.begin(), observers_.end(),
                                  [id](const auto& o) { return o.first == id; }),
                   observers_.end());
}

}  // namespace harc
