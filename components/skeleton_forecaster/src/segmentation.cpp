#include "harc/skeleton/segmentation.hpp"

#include <algorithm>
#include <cmath>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {

std::vector<double> hand_speed(const std::vector<Pose>& poses, double fps, double smoothing_s) {
  if (fps <= 0) throw SkeletonError("hand_speed: fps must be > 0");
  const int n = static_cast<int>(poses.size());
  std::vector<double> raw(static_cast<std::size_t>(n), 0.0), out(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    if (!poses[static_cast<std::size_t>(i)].allFinite())
      throw SkeletonError("hand_speed: non-finite pose at frame " + std::to_string(i));
    const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
    if (a == b) continue;
    double s = 0;
    for (int j : {kWristL, kWristR})
      s = std::max(
          s, (poses[static_cast<std::size_t>(b)].row(j) - poses[static_cast<std::size_t>(a)].row(j))
                     .norm() *
                 fps / (b - a));
    raw[static_cast<std::size_t>(i)] = s;
  }
  const int half = std::max(0, static_cast<int>(std::lround(smoothing_s * fps / 2)));
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    int cnt = 0;
    for (int k = std::max(0, i - half); k <= std::min(n - 1, i + half); ++k)
      sum += raw[static_cast<std::size_t>(k)], ++cnt;
    out[static_cast<std::size_t>(i)] = sum / cnt;
  }
  return out;
}

std::vector<Segment> segment_by_hand_speed(const std::vector<Pose>& poses, double fps,
                                           const SegmentationConfig& cfg) {
  if (!(cfg.rearm_speed >= cfg.pause_speed))
    throw SkeletonError("segmentation: rearm_speed must be >= pause_speed");
  const std::vector<double> v = hand_speed(poses, fps, cfg.smoothing_s);
  const int n = static_cast<int>(v.size());
  std::vector<int> cuts;
  const int min_gap = static_cast<int>(std::lround(cfg.min_segment_s * fps));
  double run_left = n > 0 ? v[0] : 0.0;  // highest speed since the last boundary
  bool armed = true;  // hysteresis: after a boundary, the next needs speed > rearm_speed first
  for (int i = 1; i + 1 < n; ++i) {
    const double x = v[static_cast<std::size_t>(i)];
    run_left = std::max(run_left, x);
    if (x > cfg.rearm_speed) armed = true;
    if (!(x <= v[static_cast<std::size_t>(i - 1)] && x < v[static_cast<std::size_t>(i + 1)]))
      continue;
    double run_right = x;  // highest speed before the next, deeper valley
    for (int k = i + 1; k < n && v[static_cast<std::size_t>(k)] >= x; ++k)
      run_right = std::max(run_right, v[static_cast<std::size_t>(k)]);
    const bool pause =
        x < cfg.pause_speed && (run_left > cfg.pause_speed || run_right > cfg.pause_speed);
    const bool dip = x < cfg.dip_ratio * run_left && x < cfg.dip_ratio * run_right;
    if (!pause && !dip) continue;
    if (!cuts.empty() && i - cuts.back() < min_gap) {
      if (x < v[static_cast<std::size_t>(cuts.back())]) cuts.back() = i;
    } else if (armed && i >= min_gap && n - i >= min_gap) {
      cuts.push_back(i);
      armed = false;
    }
    run_left = x;
  }
  std::vector<Segment> segs;
  int b = 0;
  for (int c : cuts) {
    if (c > b) segs.push_back({b, c});
    b = c;
  }
  if (n > b) segs.push_back({b, n});
  return segs;
}

}  // namespace harc::skeleton
