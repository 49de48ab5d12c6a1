#include "harc/semantic_prior/ground_truth.hpp"

#include <harc/base/check.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace harc::semantic_prior {
namespace {

/// G_σ ∗ m with a normalised kernel of radius ⌈3σ⌉ cells and zeros outside the map; also
/// returns the kernel's centre weight g0 (1 without smoothing).
cv::Mat smooth(const cv::Mat& m, double sigma_cells, double* centre_weight) {
  if (sigma_cells <= 0.0) {
    if (centre_weight != nullptr) *centre_weight = 1.0;
    return m.clone();
  }
  const int radius = static_cast<int>(std::ceil(3.0 * sigma_cells));
  const int size = 2 * radius + 1;
  const cv::Mat k = cv::getGaussianKernel(size, sigma_cells, CV_64F);
  if (centre_weight != nullptr) {
    const double c = k.at<double>(radius);
    *centre_weight = c * c;
  }
  cv::Mat out;
  cv::sepFilter2D(m, out, CV_64F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
  return out;
}

/// Clips the segment a + u (b − a), u ∈ [0, 1], to [0, w] × [0, h]; false when it misses.
bool clip(double ax, double ay, double bx, double by, double w, double h, double* u0, double* u1) {
  const double dx = bx - ax;
  const double dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax, w - ax, ay, h - ay};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      *u0 = std::max(*u0, r);
    } else {
      *u1 = std::min(*u1, r);
    }
  }
  return *u0 < *u1 || (*u0 == *u1 && dx == 0.0 && dy == 0.0);
}

}  // namespace

GroundTruthPriors ground_truth_priors(const std::vector<Trajectory>& trajectories, int height,
                                      int width, double resolution,
                                      const GroundTruthConfig& config) {
  HARC_THROW_UNLESS(std::isfinite(resolution) && resolution > 0.0, resolution);
  HARC_THROW_UNLESS(config.stop_speed_mps >= 0.0 && config.occupancy_sigma_m >= 0.0 &&
                        config.value_sigma_m >= 0.0 && config.min_time_s >= 0.0 &&
                        config.max_segment_s > 0.0,
                    config.stop_speed_mps, config.occupancy_sigma_m, config.value_sigma_m,
                    config.min_time_s, config.max_segment_s);
  GroundTruthPriors out;
  out.occupancy = FloatGrid(height, width);  // checks the bounds
  out.stop = FloatGrid(height, width);
  out.speed = FloatGrid(height, width);
  out.dwell_time = FloatGrid(height, width);
  out.mask.assign(out.occupancy.size(), 0);

  cv::Mat time = cv::Mat::zeros(height, width, CV_64F);
  cv::Mat slow = cv::Mat::zeros(height, width, CV_64F);
  cv::Mat time_speed = cv::Mat::zeros(height, width, CV_64F);
  auto add = [&](double x, double y, double dt, double v) {
    const double col = std::floor(x / resolution);
    const double row = std::floor(y / resolution);
    if (col < 0 || row < 0 || col >= width || row >= height) return;
    const int r = static_cast<int>(row);
    const int c = static_cast<int>(col);
    time.at<double>(r, c) += dt;
    time_speed.at<double>(r, c) += dt * v;
    if (v < config.stop_speed_mps) slow.at<double>(r, c) += dt;
  };
  for (const Trajectory& tr : trajectories) {
    for (std::size_t i = 0; i < tr.points.size(); ++i) {
      const TrackPoint& p = tr.points[i];
      HARC_THROW_UNLESS(std::isfinite(p.t) && std::isfinite(p.x) && std::isfinite(p.y), tr.track_id,
                        i, p.t, p.x, p.y);
      if (i == 0) continue;
      const TrackPoint& a = tr.points[i - 1];
      const double dt = p.t - a.t;
      HARC_THROW_UNLESS(dt > 0.0, tr.track_id, i, a.t, p.t);
      if (dt > config.max_segment_s) continue;
      const double dist = std::hypot(p.x - a.x, p.y - a.y);
      const double v = dist / dt;
      // Only the part inside the map is rasterised (bounded work for any input): clip the
      // segment to the map's rectangle (Liang–Barsky), share its time by length.
      double u0 = 0.0;
      double u1 = 1.0;
      if (!clip(a.x, a.y, p.x, p.y, width * resolution, height * resolution, &u0, &u1)) continue;
      const double inside = (u1 - u0) * dist;
      const int pieces = std::max(1, static_cast<int>(std::ceil(inside / (0.5 * resolution))));
      for (int k = 0; k < pieces; ++k) {
        const double u = u0 + (u1 - u0) * (k + 0.5) / pieces;
        add(a.x + u * (p.x - a.x), a.y + u * (p.y - a.y), dt * (u1 - u0) / pieces, v);
      }
    }
  }
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c)
      out.dwell_time.at(r, c) = static_cast<float>(time.at<double>(r, c));
  }

  const cv::Mat occupancy = smooth(time, config.occupancy_sigma_m / resolution, nullptr);
  const double total = cv::sum(occupancy)[0];
  const double uniform = 1.0 / static_cast<double>(out.occupancy.size());
  double g0 = 1.0;
  const cv::Mat time_s = smooth(time, config.value_sigma_m / resolution, &g0);
  const cv::Mat slow_s = smooth(slow, config.value_sigma_m / resolution, nullptr);
  const cv::Mat speed_s = smooth(time_speed, config.value_sigma_m / resolution, nullptr);
  const double threshold = std::max(config.min_time_s * g0, 1e-12);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      out.occupancy.at(r, c) =
          static_cast<float>(total > 0.0 ? occupancy.at<double>(r, c) / total : uniform);
      const double t = time_s.at<double>(r, c);
      if (t >= threshold) {
        out.mask[static_cast<std::size_t>(r) * width + c] = 1;
        out.stop.at(r, c) = static_cast<float>(std::clamp(slow_s.at<double>(r, c) / t, 0.0, 1.0));
        out.speed.at(r, c) = static_cast<float>(std::max(0.0, speed_s.at<double>(r, c) / t));
      }
    }
  }
  return out;
}

}  // namespace harc::semantic_prior
