#pragma once
// Out-of-distribution fallback: a learned forecast (the GMM/GMR or the kNN lookup over the same
// features) blended towards a damped velocity when the observed window is unfamiliar (issue 19
// item 5).
//   f = log p(x_I) / d_I                       familiarity under the GMM's input marginal
//   w = clamp((f − no_trust) / (full_trust − no_trust), 0, 1)
//   mean = w · learned mean + (1 − w) · damped velocity
//   hypotheses = the learned K with probabilities w·p_k, plus the damped velocity with 1 − w,
//   sorted by probability (so the planner sees how much the model is trusted)
// The thresholds are quantiles of f on the validation subjects (calibrate_guard): data whose
// familiarity is as low as the least familiar 1–2 % of validation windows starts to fall back.
#include <memory>

#include "harc/skeleton/gmm_forecaster.hpp"
#include "harc/skeleton/knn.hpp"

namespace harc::skeleton {

class GuardedForecaster final : public Forecaster {
 public:
  /// The GMM guarding itself ("gmm_guarded").
  /// @throws SkeletonError when the model has no enabled guard.
  explicit GuardedForecaster(std::shared_ptr<const GmmForecaster> gmm);
  /// The kNN lookup guarded by its codec GMM's familiarity ("knn_guarded").
  explicit GuardedForecaster(std::shared_ptr<const KnnForecaster> knn);
  std::string name() const override { return name_; }
  Forecast predict(const Pose* history) const override;
  /// The GMM's weight w for a familiarity f.
  double trust(double familiarity) const;

 private:
  std::shared_ptr<const GmmForecaster> gmm_;
  std::shared_ptr<const KnnForecaster> knn_;  // null: the GMM forecasts
  DampedVelocity fallback_;
  std::string name_;
};

/// Guard thresholds from the validation windows' familiarity: full_trust = its `full_quantile`
/// quantile, no_trust = full_trust − (median − full_trust) · `depth` (so depth 1 falls back
/// fully at the point as far below the low quantile as the median is above it).
/// @throws SkeletonError for an empty validation set or quantiles outside (0, 0.5).
FamiliarityGuard calibrate_guard(const GmmForecaster& gmm, const Dataset& validation,
                                 int fallback_span, double fallback_tau,
                                 double full_quantile = 0.02, double depth = 1.0);

}  // namespace harc::skeleton
