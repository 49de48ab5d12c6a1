#include "harc/introspection/topic_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace harc::introspection {

void Window::add(double v) {
  values_.push_back(v);
  while (values_.size() > window_) values_.pop_front();
}

WindowStats Window::stats() const {
  WindowStats s;
  s.samples = values_.size();
  if (values_.empty()) return s;
  double sum = 0;
  s.min = s.max = values_.front();
  for (double v : values_) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(values_.size());
  double var = 0;
  for (double v : values_) var += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(var / static_cast<double>(values_.size()));
  return s;
}

void RateMeter::arrival(int64_t t_ns) {
  if (last_ns_ >= 0 && t_ns >= last_ns_) periods_.add(static_cast<double>(t_ns - last_ns_) * 1e-9);
  last_ns_ = t_ns;
}

double RateMeter::rate_hz() const {
  const auto s = periods_.stats();
  return s.samples && s.mean > 0 ? 1.0 / s.mean : 0.0;
}

std::string RateMeter::report() const {
  const auto s = periods_.stats();
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "average rate: %.3f Hz\n  min: %.6fs max: %.6fs std dev: %.6fs window: %zu",
                rate_hz(), s.min, s.max, s.stddev, s.samples + (s.samples ? 1 : 0));
  return buf;
}

void BandwidthMeter::sample(int64_t t_ns, std::size_t bytes) {
  samples_.emplace_back(t_ns, bytes);
  while (samples_.size() > window_) samples_.pop_front();
}

double BandwidthMeter::bytes_per_second() const {
  if (samples_.size() < 2) return 0.0;
  const double span = static_cast<double>(samples_.back().first - samples_.front().first) * 1e-9;
  if (span <= 0) return 0.0;
  double bytes = 0;
  // The first sample opens the span; the bytes that arrived within it are the others.
  for (std::size_t i = 1; i < samples_.size(); ++i)
    bytes += static_cast<double>(samples_[i].second);
  return bytes / span;
}

std::string BandwidthMeter::report() const {
  std::size_t mn = SIZE_MAX, mx = 0;
  double sum = 0;
  for (const auto& [t, b] : samples_) {
    mn = std::min(mn, b);
    mx = std::max(mx, b);
    sum += static_cast<double>(b);
  }
  if (samples_.empty()) mn = 0;
  const double mean = samples_.empty() ? 0.0 : sum / static_cast<double>(samples_.size());
  return human_bytes(bytes_per_second()) + "/s from " + std::to_string(samples_.size()) +
         " messages\n" + "  message size mean: " + human_bytes(mean) +
         " min: " + human_bytes(static_cast<double>(mn)) +
         " max: " + human_bytes(static_cast<double>(mx));
}

std::string human_bytes(double bytes) {
  char buf[40];
  if (bytes < 1000) {
    std::snprintf(buf, sizeof buf, "%.0f B", bytes);
  } else if (bytes < 1e6) {
    std::snprintf(buf, sizeof buf, "%.2f KB", bytes / 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%.2f MB", bytes / 1e6);
  }
  return buf;
}

}  // namespace harc::introspection
