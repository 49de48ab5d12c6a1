#include "harc/walker_arbitration/maneuver.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {

const char* to_string(Maneuver m) {
  switch (m) {
    case Maneuver::kLeft: return "left";
    case Maneuver::kRight: return "right";
    case Maneuver::kStraight: return "straight";
  }
  return "?";
}

SegmentFeatures segment_features(const Segment& segment) {
  SegmentFeatures f{};
  const SegmentSample& first = segment[0];
  for (int i = 0; i < kSegmentSamples; ++i) {
    const SegmentSample& s = segment[static_cast<std::size_t>(i)];
    HARC_THROW_UNLESS(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta) &&
                          std::isfinite(s.kappa),
                      i, s.x, s.y, s.theta, s.kappa);
    const double channel[kFeatureChannels] = {s.x - first.x, s.y - first.y, std::cos(s.theta),
                                              std::sin(s.theta), s.kappa};
    for (int c = 0; c < kFeatureChannels; ++c)
      f[static_cast<std::size_t>(c * kSegmentSamples + i)] = static_cast<float>(channel[c]);
  }
  return f;
}

std::optional<Segment> sample_segment(const ClothoidSpline& curve, double s_begin) {
  // A tolerance of 1e-9 m lets a segment end exactly at the curve's end despite rounding.
  if (!(s_begin >= 0.0) || s_begin + kSegmentLength > curve.length() + 1e-9) return std::nullopt;
  Segment seg{};
  for (int i = 0; i < kSegmentSamples; ++i) {
    const double s = std::min(s_begin + i * kSegmentStep, curve.length());
    const CurveState c = curve.at(s);
    seg[static_cast<std::size_t>(i)] = {c.x, c.y, c.theta, c.kappa};
  }
  return seg;
}

std::optional<Segment> segment_from_track(const std::vector<Pose2>& track) {
  if (track.size() < 2) return std::nullopt;
  // Walk back from the newest pose, accumulating travelled distance; headings are unwrapped
  // relative to the newest so interpolation never crosses the ±π seam.
  std::vector<double> dist{0.0};  // distance back from the newest pose
  std::vector<Pose2> poses{track.back()};
  double theta_prev = track.back().theta;
  for (std::size_t k = track.size() - 1; k-- > 0;) {
    const Pose2& p = track[k];
    const Pose2& q = poses.back();
    const double d = std::hypot(q.x - p.x, q.y - p.y);
    const double theta = theta_prev + wrap_angle(p.theta - theta_prev);
    theta_prev = theta;
    dist.push_back(dist.back() + d);
    poses.push_back({p.x, p.y, theta});
    if (dist.back() >= kSegmentLength) break;
  }
  if (dist.back() < kSegmentLength) return std::nullopt;
  Segment seg{};
  std::size_t j = 0;  // poses[j], poses[j+1] bracket the wanted distance back
  for (int i = kSegmentSamples - 1; i >= 0; --i) {
    const double back = (kSegmentSamples - 1 - i) * kSegmentStep;
    while (j + 1 < poses.size() - 1 && dist[j + 1] < back) ++j;
    const double span = dist[j + 1] - dist[j];
    const double u = span > 0.0 ? (back - dist[j]) / span : 0.0;
    const Pose2& a = poses[j];
    const Pose2& b = poses[j + 1];
    seg[static_cast<std::size_t>(i)] = {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y),
                                        a.theta + u * (b.theta - a.theta), 0.0};
  }
  for (int i = 0; i < kSegmentSamples; ++i) {
    const int lo = i == 0 ? 0 : i - 1;
    const int hi = i == kSegmentSamples - 1 ? i : i + 1;
    seg[static_cast<std::size_t>(i)].kappa =
        (seg[static_cast<std::size_t>(hi)].theta - seg[static_cast<std::size_t>(lo)].theta) /
        ((hi - lo) * kSegmentStep);
  }
  return seg;
}

const std::vector<BehaviourEntry>* BehaviourGrid::at(Point2 p) const {
  if (!(cell_size > 0.0)) return nullptr;
  const double fx = std::floor((p.x - origin.x) / cell_size);
  const double fy = std::floor((p.y - origin.y) / cell_size);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return nullptr;
  const auto index =
      static_cast<std::size_t>(fy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(fx);
  return index < cells.size() ? &cells[index] : nullptr;
}

}  // namespace harc::walker_arbitration
