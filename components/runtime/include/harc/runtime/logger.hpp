#pragma once
// A logger that names its component: `[WARN] [1718.204] [can_bridge]: heartbeat lost`.
// Lines go to stderr; the last error is kept for /harc/health. Thread-safe.
// Output is bounded whatever a peer makes a component say: each logger passes a burst of
// lines and then a steady rate (kDefaultLinesPerSecond), counts what it drops and says so on
// the next line it prints ("N lines suppressed"); a line longer than kMaxLineBytes is cut.

#include <harc/base/diagnostics.hpp>
#include <harc/base/error.hpp>
#include <harc/base/rate_limit.hpp>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace harc {

class Logger {
 public:
  static constexpr double kDefaultLinesPerSecond = 50.0;
  static constexpr double kDefaultBurstLines = 200.0;
  static constexpr std::size_t kMaxLineBytes = 4096;

  explicit Logger(std::string name);
  ~Logger();

  template <class... Args>
  void debug(Args&&... a) {
    write(LogLevel::kDebug, str(std::forward<Args>(a)...));
  }
  template <class... Args>
  void info(Args&&... a) {
    write(LogLevel::kInfo, str(std::forward<Args>(a)...));
  }
  template <class... Args>
  void warn(Args&&... a) {
    write(LogLevel::kWarn, str(std::forward<Args>(a)...));
  }
  template <class... Args>
  void error(Args&&... a) {
    write(LogLevel::kError, str(std::forward<Args>(a)...));
  }

  void write(LogLevel level, const std::string& message);
  /// Writes what a core reported (harc::Diagnostics::take()), each line at its level.
  void write(const std::vector<Diagnostic>& diagnostics);
  const std::string& name() const { return name_; }

  /// Process-wide threshold (default info, or HARC_LOG_LEVEL).
  static void set_threshold(LogLevel level);
  static LogLevel threshold();
  /// Called for every line at warn or above (the health reporter listens here).
  void set_sink(std::function<void(LogLevel, const std::string&)> sink);
  /// Replaces this logger's output limit (InvalidArgument unless per_second > 0, burst >= 1).
  void set_rate_limit(double lines_per_second, double burst_lines);
  /// Lines this logger did not print because of its rate limit, over its life.
  uint64_t suppressed_lines() const;

 private:
  std::string name_;
  std::mutex sink_mutex_;
  std::function<void(LogLevel, const std::string&)> sink_;
  mutable std::mutex limit_mutex_;
  RateLimiter limit_{kDefaultLinesPerSecond, kDefaultBurstLines};
};

}  // namespace harc
