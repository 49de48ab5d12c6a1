#include <harc/runtime/logger.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace harc {
namespace {

LogLevel initial_threshold() {
  const char* env = std::getenv("HARC_LOG_LEVEL");
  if (env == nullptr) return LogLevel::kInfo;
  try {
    return parse_log_level(env);
  } catch (const ConfigError&) {
    return LogLevel::kInfo;
  }
}

std::atomic<int>& threshold_storage() {
  static std::atomic<int> level{static_cast<int>(initial_threshold())};
  return level;
}

std::mutex& output_mutex() {
  static std::mutex m;
  return m;
}

const char* label(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "DEBUG";
    case LogLevel::kInfo: return "INFO";
    case LogLevel::kWarn: return "WARN";
    case LogLevel::kError: return "ERROR";
  }
  return "?";
}

void print_line(LogLevel level, const std::string& name, const std::string& message) {
  const double t =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::lock_guard<std::mutex> lock(output_mutex());
  if (message.size() > Logger::kMaxLineBytes) {
    std::fprintf(stderr, "[%s] [%.6f] [%s]: %.*s... (%zu more bytes cut)\n", label(level), t,
                 name.c_str(), static_cast<int>(Logger::kMaxLineBytes), message.c_str(),
                 message.size() - Logger::kMaxLineBytes);
  } else {
    std::fprintf(stderr, "[%s] [%.6f] [%s]: %s\n", label(level), t, name.c_str(), message.c_str());
  }
  std::fflush(stderr);
}

Time steady_now() {
  return Time(
      std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

}  // namespace

Logger::Logger(std::string name) : name_(std::move(name)) {}

Logger::~Logger() {
  uint64_t suppressed = 0;
  {
    std::lock_guard<std::mutex> lock(limit_mutex_);
    suppressed = limit_.take_suppressed();
  }
  if (suppressed > 0)
    print_line(LogLevel::kWarn, name_, std::to_string(suppressed) + " log lines suppressed");
}

void Logger::set_rate_limit(double lines_per_second, double burst_lines) {
  RateLimiter limit(lines_per_second, burst_lines);
  std::lock_guard<std::mutex> lock(limit_mutex_);
  limit_ = limit;
}

uint64_t Logger::suppressed_lines() const {
  std::lock_guard<std::mutex> lock(limit_mutex_);
  return limit_.suppressed_total();
}

void Logger::set_threshold(LogLevel level) { threshold_storage() = static_cast<int>(level); }
LogLevel Logger::threshold() { return static_cast<LogLevel>(threshold_storage().load()); }

void Logger::set_sink(std::function<void(LogLevel, const std::string&)> sink) {
  std::lock_guard<std::mutex> lock(sink_mutex_);
  sink_ = std::move(sink);
}

void Logger::write(const std::vector<Diagnostic>& diagnostics) {
  for (const auto& d : diagnostics) write(d.level, d.text);
}

void Logger::write(LogLevel level, const std::string& message) {
  if (level >= LogLevel::kWarn) {
    std::lock_guard<std::mutex> lock(sink_mutex_);
    if (sink_) sink_(level, message);
  }
  if (static_cast<int>(level) < threshold_storage().load()) return;
  uint64_t suppressed = 0;
  {
    std::lock_guard<std::mutex> lock(limit_mutex_);
    if (!limit_.admit(steady_now())) return;
    suppressed = limit_.take_suppressed();
  }
  if (suppressed > 0) {
    print_line(LogLevel::kWarn, name_,
               std::to_string(suppressed) + " log lines suppressed (rate limit)");
  }
  print_line(level, name_, message);
}

}  // namespace harc
