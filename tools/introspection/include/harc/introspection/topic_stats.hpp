#pragma once
// Sliding-window statistics behind `harc topic hz|bw|delay`: arrival times (ns) in, rate,
// period, bandwidth and delay figures out. DDS-free, time passed in.
#include <cstdint>
#include <deque>
#include <string>

namespace harc::introspection {

struct WindowStats {
  std::size_t samples = 0;  ///< values in the window
  double mean = 0, min = 0, max = 0, stddev = 0;
};

/// Mean/min/max/std of the last `window` values.
class Window {
 public:
  explicit Window(std::size_t window) : window_(window ? window : 1) {}
  void add(double v);
  WindowStats stats() const;
  std::size_t size() const { return values_.size(); }

 private:
  std::size_t window_;
  std::deque<double> values_;
};

/// Rate from arrival times: periods between consecutive arrivals (s) in a Window.
class RateMeter {
 public:
  explicit RateMeter(std::size_t window) : periods_(window) {}
  void arrival(int64_t t_ns);
  /// Rate (Hz) = 1 / mean period; 0 before two arrivals.
  double rate_hz() const;
  WindowStats periods() const { return periods_.stats(); }
  /// "average rate: 10.000 Hz\n  min: 0.099s max: 0.101s std dev: 0.00050s window: 10"
  std::string report() const;

 private:
  Window periods_;
  int64_t last_ns_ = -1;
};

/// Bytes per second over the samples of the window.
class BandwidthMeter {
 public:
  explicit BandwidthMeter(std::size_t window) : window_(window ? window : 1) {}
  void sample(int64_t t_ns, std::size_t bytes);
  double bytes_per_second() const;
  std::string report() const;

 private:
  std::size_t window_;
  std::deque<std::pair<int64_t, std::size_t>> samples_;
};

/// "12.3 KB" style sizes (1 KB = 1000 B, as ros2 topic bw prints).
std::string human_bytes(double bytes);

}  // namespace harc::introspection
