#include "harc/bag/playback.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace harc::bag {

PlaybackClock::PlaybackClock(uint64_t first_log_time, TimePoint start, double rate,
                             std::chrono::nanoseconds max_gap)
    : previous_(first_log_time), start_(start), rate_(rate) {
  if (!(std::isfinite(rate) && rate > 0.0)) {
    throw harc::InvalidArgument("playback rate must be a finite number > 0, got " +
                                std::to_string(rate));
  }
  if (max_gap.count() <= 0 || max_gap > std::chrono::hours(24)) {
    throw harc::InvalidArgument("playback max_gap must be in (0, 1 day], got " +
                                std::to_string(max_gap.count()) + " ns");
  }
  max_gap_ns_ = static_cast<uint64_t>(max_gap.count());
}

PlaybackClock::TimePoint PlaybackClock::due(uint64_t log_time) {
  if (log_time < previous_) {
    ++backward_jumps_;
  } else {
    uint64_t gap = log_time - previous_;  // no overflow: log_time >= previous_
    if (gap > max_gap_ns_) {
      gap = max_gap_ns_;
      ++gaps_shortened_;
    }
    // gap <= 1 day and rate >= the smallest double: the quotient may still be large, so
    // it is clamped before it becomes an integer, and the sum saturates.
    const double step = std::min(static_cast<double>(gap) / rate_, 4e18);
    const auto step_ns = static_cast<int64_t>(step);
    if (__builtin_add_overflow(offset_ns_, step_ns, &offset_ns_)) {
      offset_ns_ = std::numeric_limits<int64_t>::max();
    }
  }
  previous_ = log_time;
  // The offset from start fits a steady_clock time point unless playback ran for ~290
  // years; keep it from wrapping all the same.
  const auto headroom = TimePoint::max() - start_;
  if (std::chrono::nanoseconds(offset_ns_) > headroom) return TimePoint::max();
  return start_ + std::chrono::nanoseconds(offset_ns_);
}

std::size_t TimingStats::bucket(uint64_t abs_ns) {
  const uint64_t us = abs_ns / 1000;
  if (us < kLinear) return static_cast<std::size_t>(us);
  const int octave = 63 - __builtin_clzll(abs_ns);  // >= kFirstOctave: abs_ns >= 4096000
  const auto sub = static_cast<std::size_t>((abs_ns >> (octave - 4)) & 15);
  return kLinear + static_cast<std::size_t>(octave - kFirstOctave) * 16 + sub;
}

double TimingStats::bucket_us(std::size_t index) {
  if (index < kLinear) return static_cast<double>(index);
  const auto k = index - kLinear;
  const int octave = kFirstOctave + static_cast<int>(k / 16);
  return std::ldexp(static_cast<double>(16 + k % 16), octave - 4) / 1e3;
}

void TimingStats::add(int64_t error_ns) {
  const uint64_t a =
      error_ns < 0 ? 0 - static_cast<uint64_t>(error_ns) : static_cast<uint64_t>(error_ns);
  ++histogram_[bucket(a)];
  ++count_;
  sum_abs_ns_ += static_cast<double>(a);
  max_abs_ns_ = std::max(max_abs_ns_, a);
}

double TimingStats::mean_abs_us() const {
  return count_ == 0 ? 0.0 : sum_abs_ns_ / static_cast<double>(count_) / 1e3;
}

double TimingStats::max_abs_us() const { return static_cast<double>(max_abs_ns_) / 1e3; }

double TimingStats::percentile_abs_us(double p) const {
  if (count_ == 0) return 0.0;
  const double clamped = std::clamp(std::isnan(p) ? 100.0 : p, 0.0, 100.0);
  const auto rank = std::max<uint64_t>(
      1, static_cast<uint64_t>(std::ceil(clamped / 100.0 * static_cast<double>(count_))));
  uint64_t seen = 0;
  for (std::size_t i = 0; i < kBuckets; ++i) {
    seen += histogram_[i];
    if (seen >= rank) return std::min(bucket_us(i), max_abs_us());
  }
  return max_abs_us();
}

}  // namespace harc::bag
