#pragma once
// A token bucket for anything an attacker can make happen often: log lines, error replies,
// reconnect attempts. `burst` events pass at once, then `per_second` on average; what is
// refused is counted so the next admitted event can say how many were suppressed. Time is
// passed in (steady clock), so the limiter is a value type that tests drive directly.

#include <harc/base/time.hpp>

#include <cstdint>

namespace harc {

class RateLimiter {
 public:
  /// Throws InvalidArgument unless per_second > 0 and burst >= 1.
  RateLimiter(double per_second, double burst);

  /// True when one event may pass at `now` (and takes its token).
  bool admit(Time now);
  /// Events refused since the last call, then resets the count to 0.
  uint64_t take_suppressed();
  /// Events refused over the limiter's life.
  uint64_t suppressed_total() const { return suppressed_total_; }

 private:
  double per_second_;
  double burst_;
  double tokens_;
  Time last_;
  bool started_ = false;
  uint64_t suppressed_ = 0;
  uint64_t suppressed_total_ = 0;
};

}  // namespace harc
