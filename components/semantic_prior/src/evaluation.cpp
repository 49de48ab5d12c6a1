#include "harc/semantic_prior/evaluation.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace harc::semantic_prior {

MeanStd mean_std(const std::vector<double>& values) {
  HARC_THROW_UNLESS(!values.empty(), values.size());
  MeanStd m;
  m.n = values.size();
  double sum = 0.0;
  for (double v : values) {
    HARC_THROW_UNLESS(std::isfinite(v), v);
    sum += v;
  }
  m.mean = sum / static_cast<double>(m.n);
  if (m.n > 1) {
    double sq = 0.0;
    for (double v : values) sq += (v - m.mean) * (v - m.mean);
    m.std = std::sqrt(sq / static_cast<double>(m.n - 1));
  }
  return m;
}

std::string format_mean_std(const MeanStd& m, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << m.mean << " ± " << m.std;
  return out.str();
}

void ResultsTable::add(const std::string& layer, const std::string& model, const std::string& scene,
                       const PriorMetrics& metrics) {
  if (std::find(layers_.begin(), layers_.end(), layer) == layers_.end()) layers_.push_back(layer);
  auto& models = model_order_[layer];
  if (std::find(models.begin(), models.end(), model) == models.end()) models.push_back(model);
  rows_[{layer, model}].push_back({scene, metrics});
}

std::vector<std::string> ResultsTable::models(const std::string& layer) const {
  const auto it = model_order_.find(layer);
  return it == model_order_.end() ? std::vector<std::string>{} : it->second;
}

std::vector<double> ResultsTable::values(const std::string& layer, const std::string& model,
                                         const std::string& metric) const {
  const auto it = rows_.find({layer, model});
  HARC_THROW_UNLESS(it != rows_.end(), layer, model);
  HARC_THROW_UNLESS(metric == "kl" || metric == "rkl" || metric == "emd", metric);
  std::vector<double> v;
  for (const Row& r : it->second) {
    v.push_back(metric == "kl"    ? r.metrics.kl
                : metric == "rkl" ? r.metrics.reverse_kl
                                  : r.metrics.emd_m);
  }
  return v;
}

std::string ResultsTable::markdown(const std::string& layer, int digits) const {
  std::ostringstream out;
  out << "| model | KL | rKL | EMD (m) | scenes |\n|---|---|---|---|---|\n";
  for (const std::string& model : models(layer)) {
    out << "| " << model << " | " << format_mean_std(mean_std(values(layer, model, "kl")), digits)
        << " | " << format_mean_std(mean_std(values(layer, model, "rkl")), digits) << " | "
        << format_mean_std(mean_std(values(layer, model, "emd")), digits) << " | "
        << rows_.at({layer, model}).size() << " |\n";
  }
  return out.str();
}

double ResultsTable::improvement(const std::string& layer, const std::string& model_a,
                                 const std::string& model_b, const std::string& metric) const {
  const double a = mean_std(values(layer, model_a, metric)).mean;
  const double b = mean_std(values(layer, model_b, metric)).mean;
  HARC_THROW_UNLESS(a > 0.0, a);
  return (a - b) / a;
}

std::vector<Fold> leave_one_group_out(const std::vector<std::string>& group_of_item) {
  const std::set<std::string> set(group_of_item.begin(), group_of_item.end());
  const std::vector<std::string> groups(set.begin(), set.end());
  HARC_THROW_UNLESS(groups.size() >= 2, groups.size());
  std::vector<Fold> folds;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    Fold f;
    f.held_out = groups[g];
    const std::string validation = groups.size() > 2 ? groups[(g + 1) % groups.size()] : "";
    for (std::size_t i = 0; i < group_of_item.size(); ++i) {
      if (group_of_item[i] == f.held_out) {
        f.test.push_back(i);
      } else if (!validation.empty() && group_of_item[i] == validation) {
        f.validation.push_back(i);
      } else {
        f.train.push_back(i);
      }
    }
    folds.push_back(std::move(f));
  }
  return folds;
}

}  // namespace harc::semantic_prior
