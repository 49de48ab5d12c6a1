#include "harc/skeleton/guarded_forecaster.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "harc/skeleton/error.hpp"
#include "harc/skeleton/evaluation.hpp"

namespace harc::skeleton {
namespace {
const FamiliarityGuard& enabled_guard(const std::shared_ptr<const GmmForecaster>& g) {
  if (!g) throw SkeletonError("gmm_guarded: no model");
  if (!g->guard().enabled)
    throw SkeletonError(
        "gmm_guarded: the GMM model has no familiarity guard (retrain it with "
        "skeleton_train --method gmm, which calibrates one on validation data)");
  return g->guard();
}
}  // namespace

GuardedForecaster::GuardedForecaster(std::shared_ptr<const GmmForecaster> gmm)
    : gmm_(std::move(gmm)),
      fallback_(enabled_guard(gmm_).fallback_span, gmm_->guard().fallback_tau),
      name_("gmm_guarded") {}

GuardedForecaster::GuardedForecaster(std::shared_ptr<const KnnForecaster> knn)
    : gmm_(knn ? knn->codec() : nullptr),
      knn_(std::move(knn)),
      fallback_(enabled_guard(gmm_).fallback_span, gmm_->guard().fallback_tau),
      name_("knn_guarded") {}

double GuardedForecaster::trust(double f) const {
  const FamiliarityGuard& g = gmm_->guard();
  return std::clamp((f - g.no_trust) / (g.full_trust - g.no_trust), 0.0, 1.0);
}

Forecast GuardedForecaster::predict(const Pose* history) const {
  double fam = 0;
  Forecast f;
  if (knn_) {
    fam = gmm_->familiarity(history);
    f = knn_->predict(history);
  } else {
    f = gmm_->predict(history, &fam);
  }
  const double w = trust(fam);
  Forecast fb = fallback_.predict(history);
  for (std::size_t t = 0; t < f.mean.size(); ++t) f.mean[t] = w * f.mean[t] + (1 - w) * fb.mean[t];
  for (double& p : f.probabilities) p *= w;
  f.hypotheses.push_back(std::move(fb.mean));
  f.probabilities.push_back(1 - w);
  // most probable first (stable: the GMM's order is kept among its own hypotheses)
  std::vector<std::size_t> order(f.probabilities.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return f.probabilities[a] > f.probabilities[b];
  });
  Forecast out;
  out.mean = std::move(f.mean);
  for (std::size_t i : order) {
    out.hypotheses.push_back(std::move(f.hypotheses[i]));
    out.probabilities.push_back(f.probabilities[i]);
  }
  return out;
}

FamiliarityGuard calibrate_guard(const GmmForecaster& gmm, const Dataset& val, int span, double tau,
                                 double full_quantile, double depth) {
  if (val.windows.empty()) throw SkeletonError("calibrate_guard: empty validation set");
  if (!(full_quantile > 0 && full_quantile < 0.5) || !(depth > 0))
    throw SkeletonError("calibrate_guard: quantile must be in (0, 0.5) and depth > 0");
  std::vector<double> f;
  f.reserve(val.windows.size());
  for (const auto& w : val.windows) f.push_back(gmm.familiarity(val.history(w)));
  FamiliarityGuard g;
  g.enabled = true;
  g.full_trust = quantile(f, full_quantile);
  const double median = quantile(f, 0.5);
  g.no_trust = g.full_trust - std::max(1e-6, depth * (median - g.full_trust));
  g.fallback_span = span;
  g.fallback_tau = tau;
  static_cast<void>(DampedVelocity(span, tau));  // validates span and τ
  return g;
}

}  // namespace harc::skeleton
