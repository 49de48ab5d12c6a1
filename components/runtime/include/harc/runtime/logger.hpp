#pragma once
// A logger that names its component: `[WARN] [1718.204] [can_bridge]: heartbeat lost`.
// Lines go to stderr; the last error is kept for /harc/health. Thread-safe.

#include <harc/base/diagnostics.hpp>
#include <harc/base/error.hpp>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace harc {

class Logger {
 public:
  explicit Logger(std::string name);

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

 private:
  std::string name_;
  std::mutex sink_mutex_;
  std::function<void(LogLevel, const std::string&)> sink_;
};

}  // namespace harc
