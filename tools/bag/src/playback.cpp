#include "harc/bag/playback.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace harc::bag {

PlaybackClock::PlaybackClock(uint64_t first_log_time, TimePoint start, double rate)
    : first_(first_log_time), start_(start), rate_(rate) {
  if (!(std::isfinite(rate) && rate > 0.0)) {
    throw harc::InvalidArgument("playback rate must be a finite number > 0, got " +
                                std::to_string(rate));
  }
}

PlaybackClock::TimePoint PlaybackClock::due(uint64_t log_time) const {
  if (log_time <= first_) return start_;
  const double offset_ns = static_cast<double>(log_time - first_) / rate_;
  return start_ + std::chrono::nanoseconds(static_cast<int64_t>(offset_ns));
}

void TimingStats::add(int64_t error_ns) { errors_.push_back(error_ns); }

double TimingStats::mean_abs_us() const {
  if (errors_.empty()) return 0.0;
  double sum = 0.0;
  for (auto e : errors_) sum += std::abs(static_cast<double>(e));
  return sum / static_cast<double>(errors_.size()) / 1e3;
}

double TimingStats::max_abs_us() const { return percentile_abs_us(100.0); }

double TimingStats::percentile_abs_us(double p) const {
  if (errors_.empty()) return 0.0;
  std::vector<double> a;
  a.reserve(errors_.size());
  for (auto e : errors_) a.push_back(std::abs(static_cast<double>(e)));
  std::sort(a.begin(), a.end());
  const double clamped = std::clamp(p, 0.0, 100.0);
  const auto idx =
      static_cast<std::size_t>(std::ceil(clamped / 100.0 * static_cast<double>(a.size())));
  return a[std::min(a.size() - 1, idx == 0 ? 0 : idx - 1)] / 1e3;
}

}  // namespace harc::bag
