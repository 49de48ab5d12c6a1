#include <harc/base/check.hpp>
#include <harc/base/rate_limit.hpp>

#include <algorithm>
#include <cmath>

namespace harc {

RateLimiter::RateLimiter(double per_second, double burst)
    : per_second_(per_second), burst_(burst), tokens_(burst) {
  HARC_THROW_UNLESS(
      std::isfinite(per_second) && per_second > 0 && std::isfinite(burst) && burst >= 1, per_second,
      burst);
}

bool RateLimiter::admit(Time now) {
  if (!started_) {
    started_ = true;
    last_ = now;
  } else if (now > last_) {
    tokens_ = std::min(burst_, tokens_ + to_seconds(now - last_) * per_second_);
    last_ = now;
  }
  if (tokens_ >= 1.0) {
    tokens_ -= 1.0;
    return true;
  }
  ++suppressed_;
  ++suppressed_total_;
  return false;
}

uint64_t RateLimiter::take_suppressed() {
  const uint64_t n = suppressed_;
  suppressed_ = 0;
  return n;
}

}  // namespace harc
