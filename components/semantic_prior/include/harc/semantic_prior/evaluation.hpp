#pragma once
// What the evaluation CLI shares: per-scene results gathered into the thesis's Table 3.7
// layout (one row per model, KL / rKL / EMD as mean ± std over the held-out scenes, one table
// per prior layer), and the leave-one-group-out folds (a group = a layout family of the
// synthetic campus, or an SDD location; one scene per group gives leave-one-scene-out).

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "harc/semantic_prior/metrics.hpp"

namespace harc::semantic_prior {

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  ///< sample standard deviation (n − 1); 0 for one value
  std::size_t n = 0;
};

/// @throws InvalidArgument for an empty list or a non-finite value.
MeanStd mean_std(const std::vector<double>& values);
/// "0.46 ± 0.16" with `digits` after the point.
std::string format_mean_std(const MeanStd& m, int digits = 2);

/// Per-scene metrics, by prior layer ("occupancy", "stop", "speed") and model, in the order
/// they were first added.
class ResultsTable {
 public:
  void add(const std::string& layer, const std::string& model, const std::string& scene,
           const PriorMetrics& metrics);
  /// The layers and models in first-seen order.
  const std::vector<std::string>& layers() const { return layers_; }
  std::vector<std::string> models(const std::string& layer) const;
  /// The per-scene values of one metric: "kl", "rkl" or "emd".
  /// @throws InvalidArgument for an unknown layer, model or metric.
  std::vector<double> values(const std::string& layer, const std::string& model,
                             const std::string& metric) const;
  /// A Markdown table: | model | KL | rKL | EMD (m) | scenes |, mean ± std per cell.
  std::string markdown(const std::string& layer, int digits = 2) const;
  /// `model_b`'s relative improvement over `model_a` on a metric's mean: (a − b) / a.
  double improvement(const std::string& layer, const std::string& model_a,
                     const std::string& model_b, const std::string& metric) const;

 private:
  struct Row {
    std::string scene;
    PriorMetrics metrics;
  };
  std::vector<std::string> layers_;
  std::map<std::string, std::vector<std::string>> model_order_;
  std::map<std::pair<std::string, std::string>, std::vector<Row>> rows_;
};

/// One fold: the held-out group's items are the test set; the validation set (for early
/// stopping, never the test group) is the next group in order; the rest train.
struct Fold {
  std::string held_out;
  std::vector<std::size_t> train;
  std::vector<std::size_t> validation;
  std::vector<std::size_t> test;
};

/// One fold per distinct group (groups in sorted order), over items 0..n−1 where
/// group_of_item[i] names item i's group. With two groups the validation set is empty.
/// @throws InvalidArgument with fewer than two groups.
std::vector<Fold> leave_one_group_out(const std::vector<std::string>& group_of_item);

}  // namespace harc::semantic_prior
