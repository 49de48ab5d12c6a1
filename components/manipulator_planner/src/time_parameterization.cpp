#include "harc/manipulator_planner/time_parameterization.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace harc::manipulator_planner {

Trajectory rest_to_rest(const std::vector<Joints>& path, const JointLimits& limits, Time start) {
  HARC_THROW_UNLESS(!path.empty(), path.size());
  for (const Joints& q : path)
    for (double v : q) HARC_THROW_UNLESS(std::isfinite(v), v);
  Trajectory out;
  out.start = start;
  out.knots.push_back({0.0, path.front(), {}});
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Joints a = out.knots.back().q;  // a copy: the pushes below may move knots
    const Joints& b = path[i];
    Joints delta{};
    double peak = std::numeric_limits<double>::infinity();
    double accel = std::numeric_limits<double>::infinity();
    bool moves = false;
    for (std::size_t j = 0; j < 6; ++j) {
      delta[j] = b[j] - a[j];
      const double d = std::abs(delta[j]);
      if (d < 1e-12) continue;
      moves = true;
      peak = std::min(peak, limits.max_speed[j] / d);
      accel = std::min(accel, limits.max_acceleration[j] / d);
    }
    if (!moves) continue;
    // Trapezoid in s ∈ [0, 1]: accelerate for t_a, cruise for t_c, decelerate for t_a.
    double t_a = peak / accel;
    double t_c = 0.0;
    if (peak * t_a >= 1.0) {  // triangle: never reaches the peak
      t_a = std::sqrt(1.0 / accel);
      peak = accel * t_a;
    } else {
      t_c = (1.0 - peak * t_a) / peak;
    }
    const double s_a = 0.5 * accel * t_a * t_a;
    const double t0 = out.knots.back().t;
    auto knot = [&](double t, double s, double sd) {
      TrajectoryKnot k;
      k.t = t;
      for (std::size_t j = 0; j < 6; ++j) {
        k.q[j] = a[j] + delta[j] * s;
        k.qd[j] = delta[j] * sd;
      }
      return k;
    };
    TrajectoryKnot k1 = knot(t0 + t_a, s_a, peak);
    TrajectoryKnot k2 = knot(t0 + t_a + t_c, 1.0 - s_a, peak);
    TrajectoryKnot k3{t0 + 2 * t_a + t_c, b, {}};
    out.knots.push_back(k1);
    if (t_c > 1e-12) out.knots.push_back(k2);
    out.knots.push_back(k3);
  }
  return out;
}

std::vector<Joints> interpolate_segment(const Joints& a, const Joints& b, double step) {
  HARC_THROW_UNLESS(step > 0, step);
  double longest = 0.0;
  for (std::size_t j = 0; j < 6; ++j) longest = std::max(longest, std::abs(b[j] - a[j]));
  const int n = std::max(1, static_cast<int>(std::ceil(longest / step)));
  std::vector<Joints> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    Joints q{};
    for (std::size_t j = 0; j < 6; ++j) q[j] = a[j] + (b[j] - a[j]) * u;
    out.push_back(q);
  }
  return out;
}

}  // namespace harc::manipulator_planner
