#include <harc/base/diagnostics.hpp>
#include <harc/base/error.hpp>

#include <algorithm>

namespace harc {

const char* to_string(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
  }
  return "?";
}

LogLevel parse_log_level(const std::string& text) {
  if (text == "debug") return LogLevel::kDebug;
  if (text == "info") return LogLevel::kInfo;
  if (text == "warn" || text == "warning") return LogLevel::kWarn;
  if (text == "error") return LogLevel::kError;
  throw ConfigError("log level '" + text + "': expected debug, info, warn or error");
}

void Diagnostics::report(LogLevel level, std::string text) {
  if (pending_.size() >= capacity_) {
    ++dropped_since_take_;
    ++dropped_total_;
    dropped_level_ = std::max(dropped_level_, level);
    return;
  }
  pending_.push_back(Diagnostic{level, std::move(text)});
}

std::vector<Diagnostic> Diagnostics::take() {
  std::vector<Diagnostic> out;
  out.swap(pending_);
  if (dropped_since_take_ > 0) {
    out.push_back(Diagnostic{dropped_level_,
                             std::to_string(dropped_since_take_) + " more diagnostics suppressed"});
    dropped_since_take_ = 0;
    dropped_level_ = LogLevel::kDebug;
  }
  return out;
}

}  // namespace harc
