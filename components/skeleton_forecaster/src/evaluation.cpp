#include "harc/skeleton/evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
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

namespace {
// −(1/n) log Σ_k p_k Π N(truth | hyp_k, σ_t² I) over the window's n tracked joint-frames.
double mixture_nll(const Forecast& f, const Dataset& data, const WindowRef& w,
                   const std::vector<double>& sigma) {
  constexpr double kLog2Pi = 1.8378770664093453;
  std::vector<double> lp(f.hypotheses.size());
  int n = 0;
  for (std::size_t h = 0; h < f.hypotheses.size(); ++h) {
    double ll = std::log(std::max(f.probabilities[h], 1e-300));
    n = 0;
    for (int k = 0; k < kHorizon; ++k) {
      const Frame& truth = data.future_frame(w, k);
      const auto& valid = data.future_valid(w, k);
      const double s2 = sigma[static_cast<std::size_t>(k)] * sigma[static_cast<std::size_t>(k)];
      for (int j = 0; j < kJoints; ++j)
        if (valid[static_cast<std::size_t>(j)]) {
          const double e2 =
              (f.hypotheses[h][static_cast<std::size_t>(k)].row(j) - truth.position.row(j))
                  .squaredNorm();
          ll += -1.5 * (kLog2Pi + std::log(s2)) - 0.5 * e2 / s2;
          ++n;
        }
    }
    lp[h] = ll;
  }
  const double mx = *std::max_element(lp.begin(), lp.end());
  double sum = 0;
  for (double v : lp) sum += std::exp(v - mx);
  return n ? -(mx + std::log(sum)) / n : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

std::vector<double> rms_per_horizon(const Forecaster& method, const Dataset& data, int every) {
  if (every < 1) throw SkeletonError("rms_per_horizon: every must be >= 1");
  std::vector<double> sum(kHorizon, 0.0);
  std::vector<int> n(kHorizon, 0);
  for (std::size_t i = 0; i < data.windows.size(); i += static_cast<std::size_t>(every)) {
    const WindowRef& w = data.windows[i];
    const Forecast f = method.predict(data.history(w));
    for (int k = 0; k < kHorizon; ++k)
      for (int j = 0; j < kJoints; ++j)
        if (data.future_valid(w, k)[static_cast<std::size_t>(j)])
          sum[static_cast<std::size_t>(k)] +=
              (f.mean[static_cast<std::size_t>(k)].row(j) - data.future_frame(w, k).position.row(j))
                  .squaredNorm() /
              3.0,
              ++n[static_cast<std::size_t>(k)];
  }
  for (int k = 0; k < kHorizon; ++k) {
    if (n[static_cast<std::size_t>(k)] == 0) throw SkeletonError("rms_per_horizon: no windows");
    sum[static_cast<std::size_t>(k)] =
        std::sqrt(sum[static_cast<std::size_t>(k)] / n[static_cast<std::size_t>(k)]);
  }
  return sum;
}

GroupResult summarise(const std::vector<WindowScore>& scores, const Dataset& data,
                      const std::function<bool(int)>& keep, int resamples, unsigned seed) {
  GroupResult g;
  std::vector<std::string> ids;
  std::vector<double> sum, cnt;
  double best = 0, nll = 0;
  for (const auto& s : scores) {
    if (!keep(s.seq)) continue;
    const std::string& id = data.sequences[static_cast<std::size_t>(s.seq)].subject;
    auto it = std::find(ids.begin(), ids.end(), id);
    std::size_t k = static_cast<std::size_t>(it - ids.begin());
    if (it == ids.end()) ids.push_back(id), sum.push_back(0), cnt.push_back(0);
    sum[k] += s.mpjpe, cnt[k] += 1, best += s.best_of_k, nll += s.nll, ++g.windows;
  }
  g.subjects = static_cast<int>(ids.size());
  if (g.windows == 0) {
    g.mean_mm = g.ci_lo_mm = g.ci_hi_mm = std::numeric_limits<double>::quiet_NaN();
    return g;
  }
  double total = 0;
  for (double v : sum) total += v;
  g.mean_mm = 1000 * total / g.windows;
  g.best_of_k_mm = 1000 * best / g.windows;
  g.nll = nll / g.windows;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, ids.size() - 1);
  std::vector<double> boot;
  for (int b = 0; b < resamples; ++b) {
    double s = 0, c = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const std::size_t k = pick(rng);
      s += sum[k], c += cnt[k];
    }
    boot.push_back(1000 * s / c);
  }
  g.ci_lo_mm = quantile(boot, 0.025);
  g.ci_hi_mm = quantile(boot, 0.975);
  return g;
}

MethodSummary evaluate(const Forecaster& method, const Dataset& data, int every,
                       const std::vector<double>* sigma, std::vector<WindowScore>* scores) {
  if (every < 1) throw SkeletonError("evaluate: every must be >= 1");
  if (sigma && sigma->size() != static_cast<std::size_t>(kHorizon))
    throw SkeletonError("evaluate: sigma needs one value per horizon frame");
  if (scores) scores->clear();
  double nll_sum = 0;
  MethodSummary s;
  s.method = method.name();
  std::vector<double> all, a04, a05, a1, a2, best, ms;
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
    push_if(a04, window_mpjpe(f.mean, data, w, 11, 11));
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
    const double nll =
        sigma ? mixture_nll(f, data, w, *sigma) : std::numeric_limits<double>::quiet_NaN();
    nll_sum += nll;
    if (scores) scores->push_back({w.seq, e, b, nll});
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
  s.at_0_4s_mm = 1000 * mean(a04);
  s.at_0_5s_mm = 1000 * mean(a05);
  s.at_1s_mm = 1000 * mean(a1);
  s.at_2s_mm = 1000 * mean(a2);
  s.best_of_k_mm = 1000 * mean(best);
  s.top_is_closest = static_cast<double>(top_best) / static_cast<double>(all.size());
  s.p50_ms = quantile(ms, 0.5);
  s.p99_ms = quantile(ms, 0.99);
  s.nll = nll_sum / static_cast<double>(all.size());
  return s;
}

DampedVelocity tune_damped_velocity(const Dataset& val, int every, std::string* log) {
  double best = std::numeric_limits<double>::infinity();
  int best_span = 2;
  double best_tau = 0;
  for (int span : {2, 3, 5, 8, 12})
    for (double tau : {0.0, 3.0, 6.0, 10.0, 15.0, 25.0, 40.0, 80.0}) {
      const double e = evaluate(DampedVelocity(span, tau), val, every).mean_mm;
      if (log) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "damped velocity span %d tau %.0f: validation %.2f mm\n",
                      span, tau, e);
        *log += buf;
      }
      if (e < best) best = e, best_span = span, best_tau = tau;
    }
  return DampedVelocity(best_span, best_tau);
}

double separation_auc(std::vector<double> pos, std::vector<double> neg) {
  if (pos.empty() || neg.empty()) throw SkeletonError("separation_auc: empty sample");
  std::sort(neg.begin(), neg.end());
  double wins = 0;
  for (double p : pos) {
    const auto lo = std::lower_bound(neg.begin(), neg.end(), p);
    const auto hi = std::upper_bound(lo, neg.end(), p);
    wins += static_cast<double>(lo - neg.begin()) + 0.5 * static_cast<double>(hi - lo);
  }
  return wins / (static_cast<double>(pos.size()) * static_cast<double>(neg.size()));
}

std::string format_table(const std::vector<MethodSummary>& rows) {
  std::ostringstream o;
  o << "| method | windows | MPJPE mm | 95 % CI (subjects) | std | p5 | p95 | @0.4 s | @0.5 s | @1 "
       "s "
       "| @2 s "
       "| K | best-of-K | NLL | top = closest | p50 ms | p99 ms |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[640], ci[64], nll[32];
  for (const auto& r : rows) {
    if (r.ci_hi_mm > 0) std::snprintf(ci, sizeof ci, "%.1f–%.1f", r.ci_lo_mm, r.ci_hi_mm);
    else std::snprintf(ci, sizeof ci, "–");
    if (std::isfinite(r.nll)) std::snprintf(nll, sizeof nll, "%.2f", r.nll);
    else std::snprintf(nll, sizeof nll, "–");
    std::snprintf(
        buf, sizeof buf,
        "| %s | %d | %.1f | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %.1f | %s "
        "| %.0f %% | %.3f | %.3f |\n",
        r.method.c_str(), r.windows, r.mean_mm, ci, r.std_mm, r.p5_mm, r.p95_mm, r.at_0_4s_mm,
        r.at_0_5s_mm, r.at_1s_mm, r.at_2s_mm, r.hypotheses, r.best_of_k_mm, nll,
        100 * r.top_is_closest, r.p50_ms, r.p99_ms);
    o << buf;
  }
  return o.str();
}

}  // namespace harc::skeleton
