#include "harc/can/encoder.hpp"

#include <cmath>

namespace harc::can {

IncrementalEncoder::IncrementalEncoder(double counts_per_rev, int direction)
    : counts_per_rev_(counts_per_rev), direction_(direction < 0 ? -1 : 1) {}

void IncrementalEncoder::reset() {
  have_ = false;
  ticks_ = 0;
  speed_ = 0.0;
}

void IncrementalEncoder::update(uint32_t raw, Duration sample_time) {
  if (!have_) {
    have_ = true;
    last_raw_ = raw;
    last_time_ = sample_time;
    return;
  }
  // Two's-complement difference: correct across the 2^32 wrap in either direction.
  const int32_t delta = static_cast<int32_t>(raw - last_raw_);
  ticks_ += static_cast<int64_t>(delta) * direction_;
  const double dt = std::chrono::duration<double>(sample_time - last_time_).count();
  if (dt > 0) speed_ = direction_ * delta / counts_per_rev_ * 2.0 * M_PI / dt;
  last_raw_ = raw;
  last_time_ = sample_time;
}

double IncrementalEncoder::angle_rad() const {
  return static_cast<double>(ticks_) / counts_per_rev_ * 2.0 * M_PI;
}

}  // namespace harc::can
