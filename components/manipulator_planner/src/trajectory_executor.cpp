#include "harc/manipulator_planner/trajectory_executor.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace harc::manipulator_planner {

TrajectoryExecutor::TrajectoryExecutor(const ArmModel& arm, SsmConfig config, double resume_scale)
    : arm_(arm), config_(config), resume_scale_(resume_scale) {}

namespace {

void check_knots(const Trajectory& trajectory) {
  HARC_THROW_UNLESS(!trajectory.knots.empty(), trajectory.knots.size());
  for (std::size_t i = 1; i < trajectory.knots.size(); ++i)
    HARC_THROW_UNLESS(trajectory.knots[i].t > trajectory.knots[i - 1].t, i);
}

/// The end of the stationary segment containing τ (both knots at one configuration, at
/// rest), or nullopt when the arm moves there. Before the first knot the plan holds it.
std::optional<double> stationary_until(const Trajectory& trajectory, double tau) {
  const auto& k = trajectory.knots;
  if (tau < k.front().t) return k.front().t;
  const auto next = std::upper_bound(k.begin(), k.end(), tau,
                                     [](double v, const TrajectoryKnot& n) { return v < n.t; });
  if (next == k.end()) return std::nullopt;  // at the end: finishing, not waiting
  const TrajectoryKnot& a = *(next - 1);
  const TrajectoryKnot& b = *next;
  for (std::size_t j = 0; j < 6; ++j)
    if (a.q[j] != b.q[j] || a.qd[j] != 0.0 || b.qd[j] != 0.0) return std::nullopt;
  return b.t;
}

}  // namespace

void TrajectoryExecutor::follow(Trajectory trajectory, std::optional<Time> now) {
  check_knots(trajectory);
  q_ = trajectory.knots.front().q;
  bool at_rest = true;
  for (double v : trajectory.knots.front().qd) at_rest = at_rest && v == 0.0;
  if (!at_rest) time_scale_ = 0.0;
  clock_ = now.value_or(trajectory.start);
  trajectory_ = std::move(trajectory);
  tau_ = 0.0;
  halting_ = false;
  retreating_ = false;
}

void TrajectoryExecutor::retreat(Trajectory trajectory, Time now) {
  follow(std::move(trajectory), now);
  retreating_ = true;
  in_protective_stop_ = false;
  ++counters_.retreats;
}

void TrajectoryExecutor::splice(double junction, const Trajectory& continuation) {
  HARC_THROW_UNLESS(trajectory_.has_value(), "splice needs a plan being followed");
  check_knots(continuation);
  HARC_THROW_UNLESS(junction >= tau_ - 1e-12 && junction <= trajectory_->duration(), junction,
                    tau_);
  const TrajectoryKnot at_junction = trajectory_->at(junction);
  const TrajectoryKnot& first = continuation.knots.front();
  for (std::size_t j = 0; j < 6; ++j) {
    HARC_THROW_UNLESS(std::abs(first.q[j] - at_junction.q[j]) <= 1e-6, j, first.q[j],
                      at_junction.q[j]);
    // Trajectory::at reports rest at the last knot; the knot's own velocity is what counts.
    const double v = junction < trajectory_->duration() ? at_junction.qd[j] : 0.0;
    HARC_THROW_UNLESS(std::abs(first.qd[j] - v) <= 1e-6, j, first.qd[j], v);
  }
  const double offset = junction - first.t;
  std::vector<TrajectoryKnot> knots;
  for (const TrajectoryKnot& k : trajectory_->knots)
    if (k.t < junction - 1e-9) knots.push_back(k);
  // The junction itself, with the old plan's exact state there, then the continuation.
  knots.push_back({junction, at_junction.q, first.qd});
  for (std::size_t i = 1; i < continuation.knots.size(); ++i) {
    TrajectoryKnot k = continuation.knots[i];
    k.t += offset;
    knots.push_back(k);
  }
  trajectory_->knots = std::move(knots);
  trajectory_->start = continuation.start - from_seconds(offset);
  halting_ = false;
}

double TrajectoryExecutor::schedule_lag_s() const {
  if (!trajectory_) return 0.0;
  return std::max(0.0, to_seconds(clock_ - trajectory_->start) - tau_);
}

void TrajectoryExecutor::hold(const Joints& q) {
  trajectory_.reset();
  q_ = q;
  qd_ = {};
  tau_ = 0.0;
  time_scale_ = 0.0;
  halting_ = false;
  retreating_ = false;
}

ExecutorStep TrajectoryExecutor::step(double dt, double separation_m, double max_scale) {
  HARC_THROW_UNLESS(dt > 0, dt);
  ExecutorStep out;
  out.protective = protective_separation(arm_, q_, qd_, config_);
  if (!trajectory_) {
    out.ssm_scale = ssm_speed_scale(separation_m, out.protective.total_m, config_);
    out.q = q_;
    out.finished = true;
    in_protective_stop_ = false;
    return out;
  }
  // Path derivatives at τ: q' from the Hermite, q'' by a central difference of q'.
  constexpr double kH = 1e-4;
  const TrajectoryKnot here = trajectory_->at(tau_);
  const TrajectoryKnot ahead = trajectory_->at(tau_ + kH);
  const TrajectoryKnot behind = trajectory_->at(std::max(0.0, tau_ - kH));
  const double span = tau_ + kH - std::max(0.0, tau_ - kH);
  out.ssm_scale = ssm_time_scale(arm_, q_, here.qd, separation_m, config_);
  if (!retreating_) {  // backing away is neither a protective stop nor a slowdown
    if (out.ssm_scale == 0.0 && !in_protective_stop_) {
      in_protective_stop_ = true;
      ++counters_.protective_stops;
    } else if (in_protective_stop_ && out.ssm_scale >= resume_scale_) {
      in_protective_stop_ = false;
    }
    if (out.ssm_scale < 0.9 && slowdown_armed_) {
      ++counters_.slowdowns;
      slowdown_armed_ = false;
    } else if (out.ssm_scale >= 1.0) {
      slowdown_armed_ = true;
    }
  }
  const double target = halting_ || in_protective_stop_ ? 0.0
                        : retreating_                   ? 1.0
                                      : std::clamp(std::min(out.ssm_scale, max_scale), 0.0, 1.0);
  const double s = time_scale_;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < 6; ++j) {
    const double d1 = here.qd[j];
    const double d2 = (ahead.qd[j] - behind.qd[j]) / span;
    // Speeding up at the planning acceleration, braking at the braking deceleration.
    const double a = target < s ? std::max(arm_.limits().max_acceleration[j],
                                           config_.braking_deceleration_rad_s2)
                                : arm_.limits().max_acceleration[j];
    if (std::abs(d1) < 1e-9) continue;  // σ̇ does not move this joint
    double l = (-a - d2 * s * s) / d1, h = (a - d2 * s * s) / d1;
    if (l > h) std::swap(l, h);
    lo = std::max(lo, l);
    hi = std::min(hi, h);
  }
  double rate = (target - s) / dt;
  if (lo <= hi) {
    rate = std::clamp(rate, lo, hi);
  } else {
    rate = std::min(rate, 0.0);  // cannot happen within limits; never speed up then
  }
  const double next = std::clamp(s + rate * dt, 0.0, 1.0);
  clock_ += from_seconds(dt);
  if (const auto wait_end = stationary_until(*trajectory_, tau_)) {
    // Waiting: on the clock, catching up when behind schedule, never past the wait's end.
    const double on_schedule = to_seconds(clock_ - trajectory_->start);
    tau_ = std::min(*wait_end, std::max(tau_ + dt, on_schedule));
  } else {
    tau_ += 0.5 * (s + next) * dt;
  }
  time_scale_ = next;
  const double duration = trajectory_->duration();
  const TrajectoryKnot k = trajectory_->at(std::min(tau_, duration));
  q_ = k.q;
  for (std::size_t j = 0; j < 6; ++j) qd_[j] = k.qd[j] * time_scale_;
  if (tau_ >= duration) {
    qd_ = {};
    out.finished = true;
    trajectory_.reset();
    time_scale_ = 0.0;
    retreating_ = false;
  }
  out.q = q_;
  out.qd = qd_;
  out.time_scale = time_scale_;
  return out;
}

}  // namespace harc::manipulator_planner
