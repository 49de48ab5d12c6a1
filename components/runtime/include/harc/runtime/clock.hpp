#pragma once
// Clocks a component can be given: steady (monotonic), system (wall, comparable across
// hosts: the default, as ROS time is), or simulated (advanced by /clock messages, so that
// tests run faster than real time and repeat exactly).

#include <harc/base/time.hpp>

#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace harc {

enum class ClockType { kSteady, kSystem, kSimulated };

/// Parses "steady" | "system" | "sim"; throws ConfigError otherwise.
ClockType parse_clock_type(const std::string& text);
const char* to_string(ClockType type);

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time now() const = 0;
  virtual ClockType type() const = 0;
};

class SteadyClock final : public Clock {
 public:
  Time now() const override;
  ClockType type() const override { return ClockType::kSteady; }
};

class SystemClock final : public Clock {
 public:
  Time now() const override;
  ClockType type() const override { return ClockType::kSystem; }
};

/// Simulated time: starts at zero, moves only when set(). Thread-safe. Observers (executors
/// waiting for timers) are told of every change.
class SimClock final : public Clock {
 public:
  Time now() const override;
  ClockType type() const override { return ClockType::kSimulated; }
  /// Sets the time; a jump backwards is applied too (timers re-arm from the new time).
  void set(Time t);
  /// Registers a callback run (on the setter's thread) after each change; returns its id.
  int add_observer(std::function<void()> on_change);
  void remove_observer(int id);

 private:
  mutable std::mutex mutex_;
  Time now_;
  int next_id_ = 0;
  std::vector<std::pair<int, std::function<void()>>> observers_;
};

}  // namespace harc
