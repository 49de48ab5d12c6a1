#pragma once
// Time points and durations, the one time vocabulary of every harc library. A Time is
// nanoseconds since its clock's epoch: the Unix epoch for the system clock, boot for the
// steady clock, the simulation's start for simulated time (/clock). Cores take time as a
// parameter (Time now) and never read a clock themselves.

#include <chrono>
#include <cmath>
#include <cstdint>

namespace harc {

using Duration = std::chrono::nanoseconds;
using namespace std::chrono_literals;

class Time {
 public:
  constexpr Time() = default;
  constexpr explicit Time(int64_t nanoseconds) : ns_(nanoseconds) {}
  /// Rounds to the nearest nanosecond.
  static Time from_seconds(double s) { return Time(std::llround(s * 1e9)); }

  constexpr int64_t nanoseconds() const { return ns_; }
  constexpr double seconds() const { return static_cast<double>(ns_) * 1e-9; }
  constexpr bool is_zero() const { return ns_ == 0; }
  /// Since the epoch, as a duration.
  constexpr Duration since_epoch() const { return Duration(ns_); }

  constexpr Time operator+(Duration d) const { return Time(ns_ + d.count()); }
  constexpr Time operator-(Duration d) const { return Time(ns_ - d.count()); }
  constexpr Duration operator-(Time other) const { return Duration(ns_ - other.ns_); }
  constexpr Time& operator+=(Duration d) {
    ns_ += d.count();
    return *this;
  }
  constexpr bool operator==(Time o) const { return ns_ == o.ns_; }
  constexpr bool operator!=(Time o) const { return ns_ != o.ns_; }
  constexpr bool operator<(Time o) const { return ns_ < o.ns_; }
  constexpr bool operator<=(Time o) const { return ns_ <= o.ns_; }
  constexpr bool operator>(Time o) const { return ns_ > o.ns_; }
  constexpr bool operator>=(Time o) const { return ns_ >= o.ns_; }

 private:
  int64_t ns_ = 0;
};

/// Seconds as a double, for cores that take plain numbers.
constexpr double to_seconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }
/// Rounds to the nearest nanosecond.
inline Duration from_seconds(double s) { return Duration(std::llround(s * 1e9)); }
/// Milliseconds as a double (for messages and parameters in ms).
constexpr double to_milliseconds(Duration d) { return static_cast<double>(d.count()) * 1e-6; }
inline Duration from_milliseconds(double ms) { return Duration(std::llround(ms * 1e6)); }

/// A Time split as builtin_interfaces/Time is (sec, nanosec in [0, 1e9)), for any sign.
struct SecNanosec {
  int64_t sec = 0;
  uint32_t nanosec = 0;
};
constexpr SecNanosec split_seconds(Time t) {
  int64_t sec = t.nanoseconds() / 1'000'000'000;
  int64_t rem = t.nanoseconds() % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    --sec;
  }
  return SecNanosec{sec, static_cast<uint32_t>(rem)};
}
constexpr Time join_seconds(int64_t sec, uint32_t nanosec) {
  return Time(sec * 1'000'000'000 + static_cast<int64_t>(nanosec));
}

}  // namespace harc
