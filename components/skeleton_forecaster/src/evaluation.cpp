#include "harc/skeleton/evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double window_mpjpe(const std::vector<Pose>& pred, const Dataset& data, const WindowRef& w,
                    int first, int last) {
  double sum = 0;
  int n = 0;
  for (int k = first; k <= last; ++k) {
    const Frame& truth = data.future_frame(w, k);
    const auto& valid = data.future_valid(w, k);
    for (int j = 0; j < kJoints; ++j)
      if (valid[static_cast<std::size_t>(j)])
        sum += (pred[static_cast<std::size_t>(k)].row(j) - truth.position.row(j)).norm(), ++n;
  }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

MethodSummary evaluate(const Forecaster& method, const Dataset& data, int every) {
  if (every < 1) throw SkeletonError("evaluate: every must be >= 1");
  MethodSummary s;
  s.method = method.name();
  std::vector<double> all, a05, a1, a2, best, ms;
  int top_best = 0;
  for (std::size_t i = 0; i < data.windows.size(); i += static_cast<std::size_t>(every)) {
    const WindowRef& w = data.windows[i];
    const auto t0 = std::chrono::steady_clock::now();
    const Forecast f = method.predict(data.history(w));
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    const double e = window_mpjpe(f.mean, data, w);
    if (!std::isfinite(e)) continue;
    all.push_back(e);
    auto push_if = [](std::vector<double>& v, double x) {
      if (std::isfinite(x)) v.push_back(x);
    };
    push_if(a05, window_mpjpe(f.mean, data, w, 14, 14));
    push_if(a1, window_mpjpe(f.mean, data, w, 29, 29));
    push_if(a2, window_mpjpe(f.mean, data, w, 59, 59));
    double b = std::numeric_limits<double>::infinity();
    std::size_t arg = 0;
    for (std::size_t k = 0; k < f.hypotheses.size(); ++k) {
      const double ek = window_mpjpe(f.hypotheses[k], data, w);
      if (ek < b) b = ek, arg = k;
    }
    best.push_back(b);
    top_best += arg == 0;
    s.hypotheses = static_cast<int>(f.hypotheses.size());
  }
  if (all.empty()) throw SkeletonError("evaluate: no scorable windows");
  auto mean = [](const std::vector<double>& v) {
    double t = 0;
    for (double x : v) t += x;
    return v.empty() ? 0.0 : t / static_cast<double>(v.size());
  };
  s.windows = static_cast<int>(all.size());
  s.mean_mm = 1000 * mean(all);
  double var = 0;
  for (double x : all) var += (1000 * x - s.mean_mm) * (1000 * x - s.mean_mm);
  s.std_mm = std::sqrt(var / static_cast<double>(all.size()));
  s.p5_mm = 1000 * quantile(all, 0.05);
  s.p95_mm = 1000 * quantile(all, 0.95);
  s.at_0_5s_mm = 1000 * mean(a05);
  s.at_1s_mm = 1000 * mean(a1);
  s.at_2s_mm = 1000 * mean(a2);
  s.best_of_k_mm = 1000 * mean(best);
  s.top_is_closest = static_cast<double>(top_best) / static_cast<double>(all.size());
  s.p50_ms = quantile(ms, 0.5);
  s.p99_ms = quantile(ms, 0.99);
  return s;
}

std::string format_table(const std::vector<MethodSummary>& rows) {
  std::ostringstream o;
  o << "| method | windows | MPJPE mm | std | p5 | p95 | @0.5 s | @1 s | @2 s | K | best-of-K | "
       "top = closest | p50 ms | p99 ms |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf,
                  "| %s | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %.1f | %.0f "
                  "%% | %.3f | %.3f |\n",
                  r.method.c_str(), r.windows, r.mean_mm, r.std_mm, r.p5_mm, r.p95_mm, r.at_0_5s_mm,
                  r.at_1s_mm, r.at_2s_mm, r.hypotheses, r.best_of_k_mm, 100 * r.top_is_closest,
                  r.p50_ms, r.p99_ms);
    o << buf;
  }
  return o.str();
}

}  // namespace harc::skeleton
