#include "harc/manipulator_planner/trajectory_check.hpp"

#include "harc/manipulator_planner/motion_bound.hpp"

#include <algorithm>
#include <cmath>

namespace harc::manipulator_planner {

Joints peak_joint_speed(const TrajectoryKnot& a, const TrajectoryKnot& b) {
  const double h = b.t - a.t;
  Joints peak{};
  for (std::size_t j = 0; j < 6; ++j) {
    // q̇(u) = c2·u² + c1·u + c0 on u ∈ [0, 1] (derivative of the Hermite cubic, d/dt).
    const double dp = (a.q[j] - b.q[j]) / h;
    const double c2 = 6 * dp + 3 * a.qd[j] + 3 * b.qd[j];
    const double c1 = -6 * dp - 4 * a.qd[j] - 2 * b.qd[j];
    double m = std::max(std::abs(a.qd[j]), std::abs(b.qd[j]));
    if (c2 != 0.0) {
      const double u = -c1 / (2 * c2);
      if (u > 0.0 && u < 1.0) m = std::max(m, std::abs((c2 * u + c1) * u + a.qd[j]));
    }
    peak[j] = m;
  }
  return peak;
}

TrajectoryCheck certify(const Trajectory& traj, double t0, double t1, const HumanTimeline& timeline,
                        const Joints& lever, double shift, const CertifyOptions& options) {
  TrajectoryCheck out;
  if (t1 < t0) return out;
  const auto& slots = timeline.slots();
  const auto& knots = traj.knots;
  // The segment containing t: knots[seg] ≤ t < knots[seg + 1]; outside the knots the arm holds.
  auto segment_end_and_speed = [&](double t, double* seg_end) {
    if (knots.size() < 2 || t < knots.front().t) {
      *seg_end = knots.size() < 2 ? std::numeric_limits<double>::infinity() : knots.front().t;
      return 0.0;
    }
    if (t >= knots.back().t) {
      *seg_end = std::numeric_limits<double>::infinity();
      return 0.0;
    }
    const auto next = std::upper_bound(knots.begin(), knots.end(), t,
                                       [](double v, const TrajectoryKnot& k) { return v < k.t; });
    *seg_end = next->t;
    return speed_bound(lever, peak_joint_speed(*(next - 1), *next));
  };
  double t = t0;
  std::size_t k = timeline.slot_at(t + shift);
  auto fail = [&](double at) {
    out.safe = false;
    out.first_unsafe_t = at;
    return out;
  };
  while (true) {
    if (k >= slots.size()) return fail(t);
    double budget = std::numeric_limits<double>::infinity();
    if (!slots[k].capsules.empty()) {
      if (++out.evaluations > options.max_evaluations) return fail(t);
      const double d = timeline.clearance(traj.at(t).q, k);
      out.min_clearance_m = std::min(out.min_clearance_m, d);
      // margin(k) never grows with k, so a budget against it holds into later slots.
      const double margin = timeline.margin(k);
      if (d < margin) return fail(t);
      budget = d - margin;
    }
    // Spend the budget: robot motion within the slot, then the next slot's drift.
    bool fresh = true;  // no time has passed since the clearance was measured
    while (true) {
      if (t >= t1) return out;
      double seg_end = 0.0;
      const double v = segment_end_and_speed(t, &seg_end);
      const double slot_end = slots[k].t_end - shift;
      const double until = std::min({slot_end, seg_end, t1});
      const double cost = v * (until - t);
      if (cost < budget) {
        budget -= cost;
        t = until;
        fresh = false;
        if (t >= t1) return out;
        if (until == slot_end) {
          budget -= slots[k].drift_to_next;
          ++k;
          if (k >= slots.size()) return fail(t);
          if (slots[k].capsules.empty()) budget = std::numeric_limits<double>::infinity();
          if (!(budget > 0.0)) break;  // re-evaluate at the slot boundary
        }
      } else {
        // Moving with almost no budget left: measure again here (a wait or a slot crossing
        // may have used it up); only a fresh measurement this close means the steps would
        // shrink without end.
        if (budget < options.min_progress_m) {
          if (fresh) return fail(t);
          break;
        }
        t += budget / v;
        break;
      }
    }
  }
}

}  // namespace harc::manipulator_planner
