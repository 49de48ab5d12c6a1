#include "harc/manipulator_planner/motion_planner.hpp"

#include <algorithm>
#include <cstddef>
#include <ctime>

namespace harc::manipulator_planner {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kWaitOnly: return "wait_only";
    case PlanStatus::kNoSolution: return "no_solution";
    case PlanStatus::kInvalidInput: return "invalid_input";
  }
  return "?";
}

TrajectoryKnot Trajectory::at(double t) const {
  if (knots.empty()) return {t, {}, {}};
  if (t <= knots.front().t) return {t, knots.front().q, {}};
  if (t >= knots.back().t) return {t, knots.back().q, {}};
  const auto next = std::upper_bound(knots.begin(), knots.end(), t,
                                     [](double v, const TrajectoryKnot& k) { return v < k.t; });
  const TrajectoryKnot& a = *(next - 1);
  const TrajectoryKnot& b = *next;
  const double h = b.t - a.t;
  const double u = (t - a.t) / h;
  // Cubic Hermite basis and its derivative (d/dt = d/du / h).
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  const double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1;
  const double d01 = -d00, d11 = 3 * u * u - 2 * u;
  TrajectoryKnot out{t, {}, {}};
  for (std::size_t j = 0; j < out.q.size(); ++j) {
    out.q[j] = h00 * a.q[j] + h10 * h * a.qd[j] + h01 * b.q[j] + h11 * h * b.qd[j];
    out.qd[j] = (d00 * a.q[j] + d01 * b.q[j]) / h + d10 * a.qd[j] + d11 * b.qd[j];
  }
  return out;
}

}  // namespace harc::manipulator_planner
