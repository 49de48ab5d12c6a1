#pragma once
// Evaluation on held-out windows, in the layout of thesis Table 5.1 plus horizon points,
// multi-hypothesis scores and inference time.
//   MPJPE (thesis Eq. 5.1) of a window = mean over future frames and tracked joints of the
//   Euclidean error; the table reports its mean, std, 5th and 95th percentiles over windows,
//   in mm. "@0.4 s / 0.5 s / 1 s / 2 s" (the per-horizon curve) are the errors of future
//   frames 12, 15, 30 and 60 alone.
//   Mixture NLL: −(1/n) log Σ_k p_k Π_{t,j} N(truth_tj | hyp_k,tj, σ_t² I₃) over the n tracked
//   joint-frames of a window, nats per joint-frame, with σ_t given per horizon frame (the
//   evaluator uses zero velocity's RMS error at t on the validation subjects, the same σ for
//   every method), so a method is rewarded for putting probability on the right hypothesis.
//   Confidence intervals: percentile bootstrap over subjects (windows of one subject are
//   resampled together, since overlapping windows are not independent).
#include <functional>
#include <string>
#include <vector>

#include "harc/skeleton/forecaster.hpp"

namespace harc::skeleton {

struct MethodSummary {
  std::string method;
  int windows = 0;
  int hypotheses = 1;
  double mean_mm = 0, std_mm = 0, p5_mm = 0, p95_mm = 0;
  double at_0_4s_mm = 0, at_0_5s_mm = 0, at_1s_mm = 0, at_2s_mm = 0;
  double best_of_k_mm = 0;    ///< mean over windows of the best hypothesis's MPJPE
  double top_is_closest = 0;  ///< fraction of windows whose most probable hypothesis is the best
  double p50_ms = 0, p99_ms = 0;      ///< predict() wall time
  double nll = 0;                     ///< mixture NLL, nats per joint-frame (NaN without σ)
  double ci_lo_mm = 0, ci_hi_mm = 0;  ///< 95 % subject-bootstrap CI of mean_mm (0 if not run)
};

/// One scored window: its sequence, MPJPE and best-of-K MPJPE (m), mixture NLL.
struct WindowScore {
  int seq = 0;
  double mpjpe = 0, best_of_k = 0, nll = 0;
};

/// MPJPE in metres of `pred` (kHorizon poses) over future frames [first, last] of window w,
/// tracked joints only; NaN when none is tracked.
double window_mpjpe(const std::vector<Pose>& pred, const Dataset& data, const WindowRef& w,
                    int first = 0, int last = kHorizon - 1);

/// Scores `method` on every `every`-th window of `data`. With `sigma_m` (kHorizon values) the
/// mixture NLL is computed; `scores` receives every scored window when given.
MethodSummary evaluate(const Forecaster& method, const Dataset& data, int every = 1,
                       const std::vector<double>* sigma_m = nullptr,
                       std::vector<WindowScore>* scores = nullptr);

/// RMS per-joint error (m) of `method` at each horizon frame, over every `every`-th window.
std::vector<double> rms_per_horizon(const Forecaster& method, const Dataset& data, int every = 1);

/// Mean MPJPE (mm) of the windows that `keep` accepts (by sequence index) and its 95 %
/// percentile-bootstrap CI over subjects (`resamples` draws, seeded). NaN when none is kept.
struct GroupResult {
  int windows = 0, subjects = 0;
  double mean_mm = 0, ci_lo_mm = 0, ci_hi_mm = 0, best_of_k_mm = 0, nll = 0;
};
GroupResult summarise(const std::vector<WindowScore>& scores, const Dataset& data,
                      const std::function<bool(int seq)>& keep, int resamples = 2000,
                      unsigned seed = 1);

/// Grid search of DampedVelocity over span {2, 3, 5, 8, 12} × τ {0, 3, 6, 10, 15, 25, 40, 80}
/// frames on `val` (every `every`-th window); appends one line per configuration to *log.
DampedVelocity tune_damped_velocity(const Dataset& val, int every, std::string* log = nullptr);

/// Area under the ROC curve of a score that should be higher on `positive` than on `negative`
/// samples: P(score_pos > score_neg) + ½ P(equal) (Mann-Whitney U / (n_p n_n)); 0.5 = no
/// separation, 1 = perfect. Used to measure out-of-distribution detectors.
/// @throws SkeletonError when either set is empty.
double separation_auc(std::vector<double> positive, std::vector<double> negative);

/// Markdown table, one row per method.
std::string format_table(const std::vector<MethodSummary>& rows);

/// q-th quantile (0..1) by linear interpolation. @pre !v.empty()
double quantile(std::vector<double> v, double q);

}  // namespace harc::skeleton
