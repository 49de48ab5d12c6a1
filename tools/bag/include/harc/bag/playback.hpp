#pragma once
// Playback timing: when a recorded message is due on the wall clock, and how far the
// actual send times were from that (the figure `harc bag play` reports).
//
// A bag's timestamps are input like any other and may be corrupt. The clock therefore
// advances message by message, in integers: the gap to the previous message's log time,
// divided by the rate, is added to the previous due time. A gap longer than `max_gap` is
// shortened to max_gap (one absurd log time, e.g. +2^56 ns or 2^64 - 1, costs at most that
// pause, never years), and a log time earlier than the previous one plays at once and
// restarts the timing from there; both are counted so that the player can report them.
#include <harc/base/error.hpp>

#include <array>
#include <chrono>
#include <cstdint>

namespace harc::bag {

class PlaybackClock {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;
  /// @param first_log_time ns log time that plays at `start`; @param rate speed factor
  /// (2 = twice as fast); @param max_gap longest pause between two messages, in wall time
  /// at rate 1 (the pause is max_gap / rate).
  /// @throws harc::InvalidArgument unless rate is finite and > 0 and 0 < max_gap <= 1 day.
  PlaybackClock(uint64_t first_log_time, TimePoint start, double rate,
                std::chrono::nanoseconds max_gap = std::chrono::seconds(5));
  /// Wall time at which the next message, with `log_time`, is due (messages are given in
  /// play order; one before the first plays at once).
  TimePoint due(uint64_t log_time);

  uint64_t gaps_shortened() const { return gaps_shortened_; }  ///< gaps over max_gap
  uint64_t backward_jumps() const { return backward_jumps_; }  ///< log time went back

 private:
  uint64_t previous_;
  TimePoint start_;
  double rate_;
  uint64_t max_gap_ns_;
  int64_t offset_ns_ = 0;  // due time of the previous message, from start_
  uint64_t gaps_shortened_ = 0;
  uint64_t backward_jumps_ = 0;
};

/// Lateness of sends against their due times (ns; early sends count as negative), in
/// bounded memory whatever the number of samples (`--loop` plays forever): exact count,
/// mean and maximum; percentiles from a histogram with 1 us buckets up to 4 ms and 16 per
/// octave (6 % wide) above, reported as the bucket's lower edge.
class TimingStats {
 public:
  void add(int64_t error_ns);
  uint64_t count() const { return count_; }
  double mean_abs_us() const;
  double max_abs_us() const;
  double percentile_abs_us(double p) const;  ///< p in [0, 100]

 private:
  static constexpr std::size_t kLinear = 4096;  // 1 us buckets
  static constexpr int kFirstOctave = 21;       // 2^21 ns < 4096 us < 2^22 ns
  static constexpr std::size_t kBuckets = kLinear + (64 - kFirstOctave) * 16;
  static std::size_t bucket(uint64_t abs_ns);
  static double bucket_us(std::size_t index);

  std::array<uint64_t, kBuckets> histogram_{};
  uint64_t count_ = 0;
  double sum_abs_ns_ = 0;
  uint64_t max_abs_ns_ = 0;
};

}  // namespace harc::bag
