#pragma once
// The one vocabulary for what a core has to say: a level and a line of text. Cores report
// into a Diagnostics buffer (they never print); the component shell drains it into its
// logger, which feeds /harc/health (warnings and errors, the last error). The buffer is
// bounded: a core flooded by a hostile peer keeps the first `capacity` lines of a drain
// period and counts the rest, so memory and log volume stay bounded whatever it is fed.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace harc {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

/// "debug" | "info" | "warn" | "error".
const char* to_string(LogLevel level);
/// Parses the names above (and "warning"); throws ConfigError otherwise.
LogLevel parse_log_level(const std::string& text);

struct Diagnostic {
  LogLevel level = LogLevel::kInfo;
  std::string text;
  bool operator==(const Diagnostic& o) const { return level == o.level && text == o.text; }
};

class Diagnostics {
 public:
  explicit Diagnostics(std::size_t capacity = 256) : capacity_(capacity) {}

  void report(LogLevel level, std::string text);
  void info(std::string text) { report(LogLevel::kInfo, std::move(text)); }
  void warn(std::string text) { report(LogLevel::kWarn, std::move(text)); }
  void error(std::string text) { report(LogLevel::kError, std::move(text)); }

  /// Everything reported since the last take, oldest first. When lines were dropped, the
  /// last entry says how many ("N more diagnostics suppressed"), at the highest level dropped.
  std::vector<Diagnostic> take();
  bool empty() const { return pending_.empty() && dropped_since_take_ == 0; }
  /// Lines dropped because the buffer was full, over the buffer's life.
  uint64_t dropped() const { return dropped_total_; }

 private:
  std::size_t capacity_;
  std::vector<Diagnostic> pending_;
  uint64_t dropped_since_take_ = 0;
  LogLevel dropped_level_ = LogLevel::kDebug;
  uint64_t dropped_total_ = 0;
};

}  // namespace harc
