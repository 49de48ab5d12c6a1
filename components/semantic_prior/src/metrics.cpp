#include "harc/semantic_prior/metrics.hpp"

#include <harc/base/check.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace harc::semantic_prior {
namespace {

void check_inputs(const FloatGrid& p, const FloatGrid& q, const std::vector<std::uint8_t>& mask) {
  HARC_THROW_UNLESS(p.height == q.height && p.width == q.width && p.size() > 0, p.height, p.width,
                    q.height, q.width);
  HARC_THROW_UNLESS(mask.empty() || mask.size() == p.size(), mask.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    HARC_THROW_UNLESS(!std::isnan(p.values[i]) && !std::isnan(q.values[i]), i);
  }
}

bool considered(const std::vector<std::uint8_t>& mask, std::size_t i) {
  return mask.empty() || mask[i] != 0;
}

/// The values considered, clamped to [0, ∞) and divided by their sum (uniform if it is 0).
std::vector<double> distribution(const FloatGrid& g, const std::vector<std::uint8_t>& mask) {
  std::vector<double> d;
  d.reserve(g.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!considered(mask, i)) continue;
    const double v = std::isfinite(g.values[i]) ? std::max(0.0, double{g.values[i]}) : 0.0;
    d.push_back(v);
    sum += v;
  }
  HARC_THROW_UNLESS(!d.empty(), d.size());
  for (double& v : d) v = sum > 0.0 ? v / sum : 1.0 / static_cast<double>(d.size());
  return d;
}

double kl(const std::vector<double>& a, const std::vector<double>& b, double epsilon) {
  const double n = static_cast<double>(a.size());
  double total = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double pa = (a[i] + epsilon) / (1.0 + n * epsilon);
    const double pb = (b[i] + epsilon) / (1.0 + n * epsilon);
    total += pa * std::log(pa / pb);
  }
  return std::max(0.0, total);  // ≥ 0 in exact arithmetic; rounding can give −1e-17
}

/// The map as bin masses on a grid of f × f blocks (mask applied), normalised to sum 1.
cv::Mat block_masses(const FloatGrid& g, const std::vector<std::uint8_t>& mask, int f) {
  const int rows = (g.height + f - 1) / f;
  const int cols = (g.width + f - 1) / f;
  cv::Mat bins = cv::Mat::zeros(rows, cols, CV_64F);
  double sum = 0.0;
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * g.width + c;
      if (!considered(mask, i)) continue;
      const double v = std::isfinite(g.values[i]) ? std::max(0.0, double{g.values[i]}) : 0.0;
      bins.at<double>(r / f, c / f) += v;
      sum += v;
    }
  }
  if (sum > 0.0) {
    bins /= sum;
  } else {  // uniform over the cells considered
    double count = 0.0;
    for (int r = 0; r < g.height; ++r) {
      for (int c = 0; c < g.width; ++c) {
        if (considered(mask, static_cast<std::size_t>(r) * g.width + c)) {
          bins.at<double>(r / f, c / f) += 1.0;
          count += 1.0;
        }
      }
    }
    bins /= count;
  }
  return bins;
}

/// Signature rows [weight, x, y] of the bins with mass, positions in cells.
cv::Mat signature(const cv::Mat& bins, int f, int height, int width) {
  std::vector<cv::Vec3f> rows;
  for (int r = 0; r < bins.rows; ++r) {
    for (int c = 0; c < bins.cols; ++c) {
      const double w = bins.at<double>(r, c);
      if (w <= 1e-12) continue;
      // The block's centre, its extent clipped to the map.
      const double x0 = c * f;
      const double x1 = std::min<double>(width, (c + 1) * f);
      const double y0 = r * f;
      const double y1 = std::min<double>(height, (r + 1) * f);
      rows.emplace_back(static_cast<float>(w), static_cast<float>(0.5 * (x0 + x1)),
                        static_cast<float>(0.5 * (y0 + y1)));
    }
  }
  cv::Mat sig(static_cast<int>(rows.size()), 3, CV_32F);
  for (int i = 0; i < sig.rows; ++i) {
    for (int k = 0; k < 3; ++k) sig.at<float>(i, k) = rows[static_cast<std::size_t>(i)][k];
  }
  return sig;
}

}  // namespace

double kl_divergence(const FloatGrid& p, const FloatGrid& q, const std::vector<std::uint8_t>& mask,
                     double epsilon) {
  check_inputs(p, q, mask);
  HARC_THROW_UNLESS(epsilon > 0.0 && std::isfinite(epsilon), epsilon);
  return kl(distribution(p, mask), distribution(q, mask), epsilon);
}

double reverse_kl_divergence(const FloatGrid& p, const FloatGrid& q,
                             const std::vector<std::uint8_t>& mask, double epsilon) {
  return kl_divergence(q, p, mask, epsilon);
}

double emd_metres(const FloatGrid& p, const FloatGrid& q, double resolution,
                  const std::vector<std::uint8_t>& mask, const EmdOptions& options) {
  check_inputs(p, q, mask);
  HARC_THROW_UNLESS(std::isfinite(resolution) && resolution > 0.0, resolution);
  HARC_THROW_UNLESS(options.max_bins_side >= 1 && options.max_bins_side <= 256,
                    options.max_bins_side);
  if (!mask.empty()) {
    HARC_THROW_UNLESS(std::any_of(mask.begin(), mask.end(), [](std::uint8_t m) { return m != 0; }),
                      mask.size());
  }
  const int side = std::max(p.height, p.width);
  const int f = (side + options.max_bins_side - 1) / options.max_bins_side;
  const cv::Mat sp = signature(block_masses(p, mask, f), f, p.height, p.width);
  const cv::Mat sq = signature(block_masses(q, mask, f), f, q.height, q.width);
  const float cells = cv::EMD(sp, sq, cv::DIST_L2);
  return static_cast<double>(cells) * resolution;
}

PriorMetrics evaluate_prior(const FloatGrid& ground_truth, const FloatGrid& prediction,
                            double resolution, const std::vector<std::uint8_t>& mask,
                            const EmdOptions& options) {
  PriorMetrics m;
  m.kl = kl_divergence(ground_truth, prediction, mask);
  m.reverse_kl = reverse_kl_divergence(ground_truth, prediction, mask);
  m.emd_m = emd_metres(ground_truth, prediction, resolution, mask, options);
  return m;
}

}  // namespace harc::semantic_prior
