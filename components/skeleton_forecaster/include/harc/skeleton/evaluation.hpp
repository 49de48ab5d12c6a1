#pragma once
// Evaluation on held-out windows, in the layout of thesis Table 5.1 plus horizon points,
// multi-hypothesis scores and inference time.
//   MPJPE (thesis Eq. 5.1) of a window = mean over future frames and tracked joints of the
//   Euclidean error; the table reports its mean, std, 5th and 95th percentiles over windows,
//   in mm. "@0.5 s / 1 s / 2 s" are the errors of frames 15, 30 and 60 alone.
#include <string>
#include <vector>

#include "harc/skeleton/forecaster.hpp"

namespace harc::skeleton {

struct MethodSummary {
  std::string method;
  int windows = 0;
  int hypotheses = 1;
  double mean_mm = 0, std_mm = 0, p5_mm = 0, p95_mm = 0;
  double at_0_5s_mm = 0, at_1s_mm = 0, at_2s_mm = 0;
  double best_of_k_mm = 0;    ///< mean over windows of the best hypothesis's MPJPE
  double top_is_closest = 0;  ///< fraction of windows whose most probable hypothesis is the best
  double p50_ms = 0, p99_ms = 0;  ///< predict() wall time
};

/// MPJPE in metres of `pred` (kHorizon poses) over future frames [first, last] of window w,
/// tracked joints only; NaN when none is tracked.
double window_mpjpe(const std::vector<Pose>& pred, const Dataset& data, const WindowRef& w,
                    int first = 0, int last = kHorizon - 1);

/// Scores `method` on every `every`-th window of `data`.
MethodSummary evaluate(const Forecaster& method, const Dataset& data, int every = 1);

/// Markdown table, one row per method.
std::string format_table(const std::vector<MethodSummary>& rows);

/// q-th quantile (0..1) by linear interpolation. @pre !v.empty()
double quantile(std::vector<double> v, double q);

}  // namespace harc::skeleton
