#pragma once
// Playback timing: when a recorded message is due on the wall clock, and how far the
// actual send times were from that (the figure `harc bag play` reports).
#include <harc/base/error.hpp>

#include <chrono>
#include <cstdint>
#include <vector>

namespace harc::bag {

class PlaybackClock {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;
  /// @param first_log_time ns log time that plays at `start`; @param rate speed factor
  /// (2 = twice as fast). @throws harc::InvalidArgument unless rate is finite and > 0.
  PlaybackClock(uint64_t first_log_time, TimePoint start, double rate);
  /// Wall time at which a message with `log_time` is due (messages before the first play
  /// at once).
  TimePoint due(uint64_t log_time) const;

 private:
  uint64_t first_;
  TimePoint start_;
  double rate_;
};

/// Lateness of sends against their due times (ns; early sends count as negative).
class TimingStats {
 public:
  void add(int64_t error_ns);
  std::size_t count() const { return errors_.size(); }
  double mean_abs_us() const;
  double max_abs_us() const;
  double percentile_abs_us(double p) const;  ///< p in [0, 100]

 private:
  std::vector<int64_t> errors_;
};

}  // namespace harc::bag
