#include "harc/semantic_prior/class_baseline.hpp"

#include <harc/base/check.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace harc::semantic_prior {
namespace {

FloatGrid smoothed(const SemanticMap& map, const std::array<double, kNumClasses>& value,
                   double sigma_cells) {
  cv::Mat m(map.height, map.width, CV_64F);
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) m.at<double>(r, c) = value[map.at(r, c)];
  }
  if (sigma_cells > 0.0) {
    const int radius = static_cast<int>(std::ceil(3.0 * sigma_cells));
    cv::GaussianBlur(m, m, cv::Size(2 * radius + 1, 2 * radius + 1), sigma_cells, sigma_cells,
                     cv::BORDER_REPLICATE);
  }
  FloatGrid g(map.height, map.width);
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) g.at(r, c) = static_cast<float>(m.at<double>(r, c));
  }
  return g;
}

}  // namespace

ClassMeanBaseline ClassMeanBaseline::fit(const std::vector<const LabelledScene*>& scenes) {
  HARC_THROW_UNLESS(!scenes.empty(), scenes.size());
  std::array<double, kNumClasses> occ_sum{}, stop_sum{}, speed_sum{};
  std::array<int, kNumClasses> occ_n{}, value_n{};
  double all_stop = 0.0, all_speed = 0.0;
  int all_n = 0;
  for (const LabelledScene* s : scenes) {
    const SemanticMap& map = s->map;
    const ScenePriors& p = s->priors;
    HARC_THROW_UNLESS(p.occupancy.height == map.height && p.occupancy.width == map.width &&
                          p.mask.size() == map.cells.size(),
                      p.occupancy.height, p.occupancy.width, map.height, map.width);
    const double n = static_cast<double>(map.cells.size());
    std::array<double, kNumClasses> occ{}, stop{}, speed{};
    std::array<double, kNumClasses> cells{}, with_data{};
    for (std::size_t i = 0; i < map.cells.size(); ++i) {
      const std::uint8_t c = map.cells[i];
      occ[c] += p.occupancy.values[i] * n;  // relative to uniform
      cells[c] += 1.0;
      if (p.mask[i] != 0) {
        stop[c] += p.stop.values[i];
        speed[c] += p.speed.values[i];
        with_data[c] += 1.0;
      }
    }
    for (int c = 0; c < kNumClasses; ++c) {
      const auto k = static_cast<std::size_t>(c);
      if (cells[k] > 0) {
        occ_sum[k] += occ[k] / cells[k];
        ++occ_n[k];
      }
      if (with_data[k] > 0) {
        stop_sum[k] += stop[k] / with_data[k];
        speed_sum[k] += speed[k] / with_data[k];
        ++value_n[k];
        all_stop += stop[k] / with_data[k];
        all_speed += speed[k] / with_data[k];
        ++all_n;
      }
    }
  }
  ClassMeanBaseline b;
  for (int c = 0; c < kNumClasses; ++c) {
    const auto k = static_cast<std::size_t>(c);
    b.occupancy_[k] = occ_n[k] > 0 ? occ_sum[k] / occ_n[k] : 1.0;
    b.stop_[k] = value_n[k] > 0 ? stop_sum[k] / value_n[k] : (all_n > 0 ? all_stop / all_n : 0.0);
    b.speed_[k] =
        value_n[k] > 0 ? speed_sum[k] / value_n[k] : (all_n > 0 ? all_speed / all_n : 0.0);
  }
  return b;
}

ScenePriors ClassMeanBaseline::predict(const SemanticMap& map, double sigma_m) const {
  validate(map);
  HARC_THROW_UNLESS(sigma_m >= 0.0 && std::isfinite(sigma_m), sigma_m);
  const double sigma_cells = sigma_m / map.resolution;
  ScenePriors p;
  p.occupancy = smoothed(map, occupancy_, sigma_cells);
  const double total = p.occupancy.sum();
  for (float& v : p.occupancy.values) v = total > 0.0 ? static_cast<float>(v / total) : 0.0F;
  p.stop = smoothed(map, stop_, sigma_cells);
  p.speed = smoothed(map, speed_, sigma_cells);
  p.mask.assign(map.cells.size(), 1);
  return p;
}

}  // namespace harc::semantic_prior
