#include "harc/manipulator_planner/planner_loop.hpp"

#include "harc/manipulator_planner/baseline_planners.hpp"
#include "harc/manipulator_planner/human_timeline.hpp"
#include "harc/manipulator_planner/motion_bound.hpp"
#include "harc/manipulator_planner/speed_separation.hpp"
#include "harc/manipulator_planner/time_parameterization.hpp"
#include "harc/manipulator_planner/trajectory_check.hpp"

#include <harc/base/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace harc::manipulator_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double age_s(Time now, Time then) { return to_seconds(now - then); }

bool at(const Joints& a, const Joints& b, double tol) {
  for (std::size_t j = 0; j < 6; ++j)
    if (std::abs(a[j] - b[j]) > tol) return false;
  return true;
}

}  // namespace

const char* to_string(PlannerMode m) {
  switch (m) {
    case PlannerMode::kIdle: return "idle";
    case PlannerMode::kProactive: return "proactive";
    case PlannerMode::kReactive: return "reactive";
    case PlannerMode::kStopped: return "stopped";
  }
  return "?";
}

std::vector<TaskLeg> default_task_loop(const Cell& cell) {
  std::vector<const Location*> picks, places;
  for (const Location& l : cell.robot_locations)
    (l.kind == LocationKind::kPick ? picks : places).push_back(&l);
  if (picks.empty() || places.empty())
    throw ConfigError(cell.source +
                      ": the task loop needs a robot pick and a robot place location");
  std::vector<TaskLeg> legs;
  const std::size_t n = std::max(picks.size(), places.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Location& p = *picks[i % picks.size()];
    const Location& d = *places[i % places.size()];
    legs.push_back({p.name, p.kind, p.joints});
    legs.push_back({d.name, d.kind, d.joints});
  }
  return legs;
}

TimelineOptions forecast_timeline_options(const SsmConfig& ssm, bool planning) {
  TimelineOptions options;
  options.safety_margin_m = planning ? planning_clearance(ssm) : protective_separation_at_rest(ssm);
  options.near_s = ssm.planning_near_s;
  options.far_margin_m = ssm.planning_far_margin_m;
  return options;
}

PlannerLoop::PlannerLoop(const Cell& cell, const CollisionChecker& checker, MotionPlanner& planner,
                         PlannerTraits traits, PlannerLoopConfig config)
    : cell_(cell),
      checker_(checker),
      planner_(planner),
      traits_(traits),
      config_(std::move(config)),
      executor_(cell.arm, config_.ssm),
      legs_(default_task_loop(cell)),
      lever_(lever_arms(cell.arm)) {}

void PlannerLoop::set_tasks(std::vector<TaskLeg> legs) {
  pending_legs_ = legs.empty() ? default_task_loop(cell_) : std::move(legs);
}

void PlannerLoop::on_joint_state(Time stamp, const Joints& q) {
  joints_stamp_ = stamp;
  joints_ = q;
}

void PlannerLoop::on_skeleton(Time stamp, const ObservedSkeleton& skeleton, bool tracked) {
  skeleton_stamp_ = stamp;
  person_tracked_ = tracked;
  if (tracked) {
    skeleton_ = skeleton;
    person_seen_ = true;
  }
}

void PlannerLoop::on_forecast(const SkeletonForecast& forecast) {
  // Validate now (throws for a malformed one) so that planning never meets a bad forecast.
  (void)build_occupancy(skeleton_, forecast, config_.human);
  forecast_ = forecast;
}

void PlannerLoop::update_person(Time now) {
  if (!person_seen_) {
    person_.clear();
    forecast_fresh_ = false;
    return;
  }
  const double age = age_s(now, *skeleton_stamp_);
  const bool fresh = person_tracked_ && age <= config_.skeleton_timeout_s;
  const double inflation =
      fresh
          ? 0.0
          : std::min(config_.max_stale_inflation_m,
                     config_.ssm.human_speed_m_s * std::max(0.0, age - config_.skeleton_timeout_s));
  person_ = body_capsules(skeleton_.position, skeleton_.tracking, config_.human, inflation);
  forecast_fresh_ =
      fresh && forecast_ && age_s(now, forecast_->stamp) <= config_.forecast_timeout_s;
}

bool PlannerLoop::remaining_plan_unsafe() const {
  if (!executor_.trajectory() || person_.empty()) return false;
  return trajectory_clearance(checker_, *executor_.trajectory(), person_, executor_.progress_s()) <
         config_.clearance_m;
}

HumanOccupancy PlannerLoop::occupancy_now(Time now) const {
  HumanOccupancy occupancy;
  occupancy.stamp = now;
  if (traits_.uses_forecast && forecast_fresh_)
    occupancy = build_occupancy(skeleton_, *forecast_, config_.human);
  occupancy.present = person_;
  return occupancy;
}

void PlannerLoop::plan_leg(Time now, LoopStatus* status, std::optional<Trajectory>* adopted) {
  const TaskLeg& leg = legs_[leg_];
  if (at(executor_.setpoint(), leg.goal, config_.goal_tolerance_rad)) {
    dwell_until_ = now + from_seconds(config_.dwell_s);
    return;
  }
  const HumanOccupancy occupancy = occupancy_now(now);
  PlanRequest request;
  request.start = executor_.setpoint();
  request.goal = leg.goal;
  request.now = now;
  request.human = person_.empty() ? nullptr : &occupancy;
  request.budget = config_.plan_budget;
  PlanResult r = planner_.plan(request);
  ++status->plans;
  latencies_.push_back(r.planning_time_s);
  status->plan_time_s = r.planning_time_s;
  skeleton_checked_ = skeleton_stamp_;
  if (forecast_) forecast_checked_ = forecast_->stamp;
  last_check_ = now;
  if (r.status == PlanStatus::kSolved && r.trajectory.knots.size() >= 2) {
    r.trajectory.knots.front().q = executor_.setpoint();  // exact continuity
    status->min_predicted_separation_m = r.min_predicted_separation_m;
    executor_.follow(r.trajectory, now);
    *adopted = std::move(r.trajectory);
    return;
  }
  if (r.status != PlanStatus::kWaitOnly) ++status->plan_failures;
  next_attempt_ = now + from_seconds(config_.retry_period_s);
}

void PlannerLoop::halt_for_replan(Time now, LoopStatus* status) {
  executor_.halt();
  halting_for_replan_ = true;
  last_halt_ = now;
  ++status->replan_halts;
}

void PlannerLoop::check_forecast_plan(Time now, LoopStatus* status,
                                      std::optional<Trajectory>* adopted) {
  const Trajectory& plan = *executor_.trajectory();
  const double tau = executor_.progress_s();
  const HumanOccupancy occupancy = occupancy_now(now);
  // The rest of the plan as it will run from now (τ now = timeline time 0).
  // Kept while it keeps S_p at rest (below that the executor would stop on it); planned with
  // planning_clearance, S_p at rest + planning_band_m: the band is the hysteresis that keeps a
  // plan hugging the planning margin from failing at every small change of the forecast.
  const HumanTimeline timeline(cell_.arm, person_.empty() ? nullptr : &occupancy, now,
                               forecast_timeline_options(config_.ssm, false));
  const double end = plan.duration() + config_.dwell_s;
  const TrajectoryCheck check = certify(plan, tau, end, timeline, lever_, -tau);
  if (check.safe) {
    status->min_predicted_separation_m = check.min_clearance_m;
    return;  // hysteresis: a plan that is still certified is kept
  }
  // The next rest knot strictly ahead, reached before the danger.
  std::optional<double> junction;
  for (const TrajectoryKnot& k : plan.knots) {
    if (k.t <= tau + 1e-6) continue;
    if (k.t > check.first_unsafe_t - config_.junction_guard_s) break;
    if (std::all_of(k.qd.begin(), k.qd.end(), [](double v) { return v == 0.0; })) {
      junction = k.t;
      break;
    }
  }
  const bool may_halt = !last_halt_ || age_s(now, *last_halt_) >= config_.halt_hold_off_s;
  if (!junction) {
    if (may_halt) halt_for_replan(now, status);
    return;
  }
  PlanRequest request;
  request.start = plan.at(*junction).q;
  request.goal = legs_[leg_].goal;
  request.now = now + from_seconds(*junction - tau);  // on schedule; the executor absorbs lag
  request.human = person_.empty() ? nullptr : &occupancy;
  request.budget = config_.plan_budget;
  PlanResult r = planner_.plan(request);
  ++status->plans;
  latencies_.push_back(r.planning_time_s);
  status->plan_time_s = r.planning_time_s;
  if ((r.status == PlanStatus::kSolved || r.status == PlanStatus::kWaitOnly) &&
      r.trajectory.knots.size() >= 2) {
    r.trajectory.knots.front().q = request.start;
    r.trajectory.knots.front().qd = {};
    executor_.splice(*junction, r.trajectory);
    status->min_predicted_separation_m = r.min_predicted_separation_m;
    ++status->replan_splices;
    *adopted = *executor_.trajectory();
    return;
  }
  ++status->plan_failures;
  if (may_halt) halt_for_replan(now, status);
}

void PlannerLoop::retreat_if_reached(Time now, LoopStatus* status) {
  if (person_.empty()) return;
  if (executor_.retreating()) {
    // The arm must move away: brake when this step brought it closer than the last.
    const double before = checker_.distance_to_human(previous_setpoint_, person_).distance;
    if (status->separation_m < before - 1e-6) {
      executor_.halt();
      halting_for_replan_ = true;
      ++status->retreats_braked;
    }
    return;
  }
  if (!executor_.stopped() || halting_for_replan_ || !travelled_ ||
      !(status->separation_m < protective_separation_at_rest(config_.ssm)) ||
      (next_retreat_check_ && now < *next_retreat_check_))
    return;
  next_retreat_check_ = now + from_seconds(config_.retry_period_s);
  const double tau = executor_.following() ? executor_.progress_s() : travelled_tau_;
  // Only from where the arm is on that plan (not after a braked retreat left it).
  if (!at(travelled_->at(tau).q, executor_.setpoint(), 1e-6)) return;
  const RetreatPath path = retreat_path(checker_, *travelled_, tau, person_, config_.retreat);
  if (path.waypoints.size() < 2) return;
  Trajectory back = rest_to_rest(
      path.waypoints, retreat_limits(cell_.arm.limits(), config_.retreat), executor_.clock());
  executor_.retreat(std::move(back), executor_.clock());
  travelled_tau_ = path.to_tau_s;
  dwell_until_.reset();  // the leg is driven again after the retreat
  next_attempt_.reset();
  ++status->retreats;
}

LoopOutput PlannerLoop::step(Time now, double dt) {
  LoopOutput out;
  LoopStatus& st = status_;
  const bool joints_fresh =
      joints_stamp_ && age_s(now, *joints_stamp_) <= config_.joint_state_timeout_s;
  if (!joints_fresh) {
    commanding_ = false;
    st.mode = PlannerMode::kStopped;
    out.status = st;
    return out;
  }
  if (!commanding_) {  // (re)start from where the arm is
    executor_.hold(joints_);
    halting_for_replan_ = false;
    next_attempt_.reset();
    commanding_ = true;
  }
  update_person(now);
  st.separation_m =
      person_.empty() ? kInf : checker_.distance_to_human(executor_.setpoint(), person_).distance;

  // A new task replaces the current leg at once: brake on the path, then plan to its first.
  if (pending_legs_) {
    legs_ = std::move(*pending_legs_);
    pending_legs_.reset();
    leg_ = 0;
    dwell_until_.reset();
    next_attempt_.reset();
    if (executor_.following()) {
      executor_.halt();
      halting_for_replan_ = true;
    }
  }
  // Task progress: dwell, then the next leg.
  if (dwell_until_ && now >= *dwell_until_) {
    dwell_until_.reset();
    ++st.legs_completed;
    leg_ = (leg_ + 1) % legs_.size();
  }
  st.leg = legs_[leg_].location;

  // Re-plan checks for planners that follow the person.
  const bool check_due = executor_.following() && !executor_.retreating() &&
                         traits_.replans_on_human && !halting_for_replan_ &&
                         (!last_check_ || age_s(now, *last_check_) >= config_.replan_period_s);
  if (check_due && traits_.uses_forecast) {
    const std::optional<Time> stamp =
        forecast_ ? std::optional<Time>(forecast_->stamp) : std::nullopt;
    if (stamp != forecast_checked_ || skeleton_stamp_ != skeleton_checked_) {
      forecast_checked_ = stamp;
      skeleton_checked_ = skeleton_stamp_;
      last_check_ = now;
      check_forecast_plan(now, &st, &out.new_plan);
    }
  } else if (check_due && skeleton_stamp_ != skeleton_checked_) {
    skeleton_checked_ = skeleton_stamp_;
    last_check_ = now;
    if (remaining_plan_unsafe()) halt_for_replan(now, &st);
  }
  if (halting_for_replan_ && executor_.stopped()) {
    executor_.hold(executor_.setpoint());
    halting_for_replan_ = false;
    next_attempt_.reset();
  }
  if (traits_.retreats) retreat_if_reached(now, &st);
  if (!executor_.following() && !dwell_until_ && (!next_attempt_ || now >= *next_attempt_))
    plan_leg(now, &st, &out.new_plan);

  if (out.new_plan) travelled_ = executor_.trajectory();
  const bool on_plan = executor_.following() && !executor_.retreating();
  previous_setpoint_ = executor_.setpoint();
  const ExecutorStep s = executor_.step(dt, st.separation_m);
  if (on_plan) travelled_tau_ = s.finished ? travelled_->duration() : executor_.progress_s();
  if (s.finished && out.new_plan == std::nullopt && !dwell_until_ && !executor_.following() &&
      at(s.q, legs_[leg_].goal, config_.goal_tolerance_rad))
    dwell_until_ = now + from_seconds(config_.dwell_s);
  st.ssm_scale = s.ssm_scale;
  st.dwelling = dwell_until_.has_value();
  st.protective_m = s.protective.total_m;
  const bool protective_stop =
      executor_.following() && !executor_.retreating() && s.ssm_scale == 0.0;
  st.mode = protective_stop                            ? PlannerMode::kStopped
            : traits_.uses_forecast && forecast_fresh_ ? PlannerMode::kProactive
                                                       : PlannerMode::kReactive;
  out.setpoint = s.q;
  out.status = st;
  return out;
}

}  // namespace harc::manipulator_planner
