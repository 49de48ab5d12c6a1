#include "harc/walker_arbitration/reference_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {

namespace {

double squared_distance(const CurveState& c, Point2 p) {
  const double dx = p.x - c.x, dy = p.y - c.y;
  return dx * dx + dy * dy;
}

}  // namespace

Projection project(const ClothoidSpline& curve, Point2 p, double s_hint,
                   const ProjectionWindow& window) {
  HARC_THROW_UNLESS(std::isfinite(p.x) && std::isfinite(p.y), p.x, p.y);
  HARC_THROW_UNLESS(window.step > 0 && window.back >= 0 && window.ahead >= 0, window.step,
                    window.back, window.ahead);
  const double length = curve.length();
  double lo = 0.0, hi = length;
  if (s_hint >= 0.0 && std::isfinite(s_hint)) {
    lo = std::clamp(s_hint - window.back, 0.0, length);
    hi = std::clamp(s_hint + window.ahead, 0.0, length);
  }
  // Coarse: the nearest sample (bounded: the window, or the whole curve once).
  const auto count = static_cast<std::size_t>(std::ceil((hi - lo) / window.step)) + 1;
  HARC_THROW_UNLESS(count <= kMaxSamples, count);
  double best_s = lo, best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    const double s = std::min(lo + static_cast<double>(i) * window.step, hi);
    const double d2 = squared_distance(curve.at(s), p);
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s;
    }
  }
  // The nearest sample on an edge of the window that is not an end of the curve: the walker
  // left the window (a pose fix moved it, it walked off faster than the window) and the
  // nearest point lies outside. Search the whole curve once; the next hint is back inside.
  const bool windowed = lo > 0.0 || hi < length;
  if (windowed && ((best_s == lo && lo > 0.0) || (best_s >= hi - 1e-12 && hi < length)))
    return project(curve, p, -1.0, window);
  // Fine: Newton on the tangency condition inside the bracket around the best sample.
  const double b_lo = std::max(lo, best_s - window.step), b_hi = std::min(hi, best_s + window.step);
  double s = best_s;
  for (int it = 0; it < 8; ++it) {
    const CurveState c = curve.at(s);
    const double tx = std::cos(c.theta), ty = std::sin(c.theta);
    const double dx = p.x - c.x, dy = p.y - c.y;
    const double f = dx * tx + dy * ty;
    const double fp = -1.0 + c.kappa * (-dx * ty + dy * tx);
    if (std::fabs(f) < 1e-12) break;
    const double next = fp < -1e-6 ? s - f / fp : s + f;  // a flat f′: a plain gradient step
    s = std::clamp(next, b_lo, b_hi);
  }
  Projection out;
  out.state = curve.at(s);
  if (squared_distance(out.state, p) > best_d2) out.state = curve.at(best_s);  // never worse
  const double dx = p.x - out.state.x, dy = p.y - out.state.y;
  out.distance = std::hypot(dx, dy);
  out.lateral = -dx * std::sin(out.state.theta) + dy * std::cos(out.state.theta);
  return out;
}

Maneuver most_likely(const std::array<double, kManeuverCount>& probabilities) {
  const auto it = std::max_element(probabilities.begin(), probabilities.end());
  return static_cast<Maneuver>(it - probabilities.begin());
}

std::optional<ReferenceClass> grid_reference_class(const BehaviourGrid* grid, Point2 p,
                                                   double theta_star, double max_heading_mismatch) {
  if (grid == nullptr) return std::nullopt;
  const std::vector<BehaviourEntry>* entries = grid->at(p);
  if (entries == nullptr) return std::nullopt;
  ReferenceClass out;
  double best = std::numeric_limits<double>::infinity();
  for (const BehaviourEntry& e : *entries) {
    const double mismatch = std::fabs(wrap_angle(e.heading - theta_star));
    if (mismatch < best) {
      best = mismatch;
      out.maneuver = e.maneuver;
      out.heading = e.heading;
    }
  }
  if (!(best <= max_heading_mismatch)) return std::nullopt;
  out.from_grid = true;
  out.valid = true;
  return out;
}

ReferenceClass path_reference_class(const ClothoidSpline& curve, double s,
                                    const ManeuverClassifier& classifier) {
  if (curve.length() < kSegmentLength) return ReferenceClass{};  // too short to classify
  const double s_begin = std::clamp(s, 0.0, curve.length() - kSegmentLength);
  const std::optional<Segment> segment = sample_segment(curve, s_begin);
  if (!segment) return ReferenceClass{};
  ReferenceClass out;
  out.maneuver = most_likely(classifier.classify(segment_features(*segment)));
  out.heading = curve.at(std::clamp(s, 0.0, curve.length())).theta;
  out.valid = true;
  return out;
}

ReferenceClass reference_class(const BehaviourGrid* grid, Point2 p, const ClothoidSpline& curve,
                               const Projection& projection, const ManeuverClassifier& classifier,
                               double max_heading_mismatch) {
  if (auto from_grid = grid_reference_class(grid, p, projection.state.theta, max_heading_mismatch))
    return *from_grid;
  return path_reference_class(curve, projection.state.s, classifier);
}

}  // namespace harc::walker_arbitration
