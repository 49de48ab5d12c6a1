#include "harc/manipulator_planner/edge_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace harc::manipulator_planner {

EdgeProfile edge_profile(const JointLimits& limits, const Joints& a, const Joints& b) {
  double rate = std::numeric_limits<double>::infinity();
  double accel = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < 6; ++j) {
    const double delta = std::abs(b[j] - a[j]);
    if (delta <= 0.0) continue;
    rate = std::min(rate, limits.max_speed[j] / delta);
    accel = std::min(accel, limits.max_acceleration[j] / delta);
  }
  EdgeProfile p;
  if (!std::isfinite(rate)) return p;  // a == b
  // Cruise when accelerating to `rate` and back covers less than the whole path (rate²/A ≤ 1).
  if (rate * rate / accel <= 1.0) {
    p.peak_rate = rate;
    p.accel_time = rate / accel;
    p.cruise_time = (1.0 - rate * rate / accel) / rate;
  } else {
    p.peak_rate = std::sqrt(accel);
    p.accel_time = p.peak_rate / accel;
  }
  p.duration = 2 * p.accel_time + p.cruise_time;
  return p;
}

void append_edge(const EdgeProfile& p, const Joints& a, const Joints& b, double t0,
                 std::vector<TrajectoryKnot>& out) {
  auto knot = [&](double t, double s, double rate) {
    TrajectoryKnot k;
    k.t = t;
    for (std::size_t j = 0; j < 6; ++j) {
      k.q[j] = s >= 1.0 ? b[j] : a[j] + s * (b[j] - a[j]);  // the ends exactly
      k.qd[j] = rate * (b[j] - a[j]);
    }
    // Knots at (almost) the same instant would make a zero-length Hermite segment.
    if (out.empty() || t > out.back().t + 1e-9) out.push_back(k);
  };
  knot(t0, 0.0, 0.0);
  if (p.duration <= 0.0) return;
  const double s_accel = 0.5 * p.peak_rate * p.accel_time;  // s at the end of acceleration
  knot(t0 + p.accel_time, s_accel, p.peak_rate);
  if (p.cruise_time > 0.0) knot(t0 + p.accel_time + p.cruise_time, 1.0 - s_accel, p.peak_rate);
  knot(t0 + p.duration, 1.0, 0.0);
}

}  // namespace harc::manipulator_planner
