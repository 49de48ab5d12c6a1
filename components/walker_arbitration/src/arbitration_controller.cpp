#include "harc/walker_arbitration/arbitration_controller.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {

namespace {

/// Enough poses for one segment at track_spacing, with room: the track is bounded.
constexpr std::size_t kMaxTrackPoses = 256;

double seconds(Duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

ArbitrationController::ArbitrationController(const ControllerConfig& config,
                                             const ManeuverClassifier& classifier,
                                             std::shared_ptr<const BehaviourGrid> grid,
                                             std::shared_ptr<const OccupancyMap> map, Pose2 start)
    : config_(config),
      classifier_(classifier),
      grid_(std::move(grid)),
      map_(std::move(map)),
      odometry_(config.odometry, start),
      disengagement_(config.disengagement),
      epsilon_filter_(config.epsilon_time_constant_s) {
  const ControllerConfig& c = config;
  HARC_THROW_UNLESS(c.stale_after_s > 0 && c.min_speed > 0 && c.max_heading_mismatch >= 0 &&
                        c.track_spacing > 0 &&
                        c.track_spacing * kMaxTrackPoses > 2 * kSegmentLength &&
                        c.goal_tolerance >= 0 && c.max_rate_dt > 0 && c.accel_time_constant_s >= 0,
                    c.stale_after_s, c.min_speed, c.max_heading_mismatch, c.track_spacing,
                    c.goal_tolerance, c.max_rate_dt, c.accel_time_constant_s);
  HARC_THROW_UNLESS(c.law.max_torque_nm > 0 && c.baseline.max_torque_nm > 0 &&
                        c.baseline.lookahead > 0 && c.law.gain_scale > 0 &&
                        c.baseline.gain_scale > 0 && std::isfinite(c.law.gain_scale) &&
                        std::isfinite(c.baseline.gain_scale),
                    c.law.max_torque_nm, c.baseline.max_torque_nm, c.baseline.lookahead,
                    c.law.gain_scale, c.baseline.gain_scale);
  HARC_THROW_UNLESS(c.projection.step > 0 && c.projection.back >= 0 && c.projection.ahead >= 0,
                    c.projection.step, c.projection.back, c.projection.ahead);
  check_detour_config(c.detour);
  HARC_THROW_UNLESS(c.neighbourhood.radius_cells >= 0 && c.neighbourhood.radius_cells <= 8 &&
                        c.neighbourhood.max_heading_mismatch >= 0,
                    c.neighbourhood.radius_cells, c.neighbourhood.max_heading_mismatch);
  if (grid_) neighbourhood_.emplace(*grid_, c.neighbourhood);
  track_.reserve(kMaxTrackPoses);
}

void ArbitrationController::set_mode(ControlMode mode) {
  if (mode != mode_) {
    disengagement_.reset();
    epsilon_filter_.reset();
  }
  mode_ = mode;
  last_alpha_target_.reset();
}

void ArbitrationController::set_reference(ClothoidSpline reference) {
  HARC_THROW_UNLESS(reference.length() <= kMaxReferenceLength, reference.length(),
                    kMaxReferenceLength);
  reference_ = std::move(reference);
  path_class_.reset();
  s_hint_ = -1.0;  // search the whole new path once
  detour_active_ = false;
  replan_ = true;
}

void ArbitrationController::clear_reference() {
  reference_.reset();
  detour_active_ = false;
}

void ArbitrationController::set_obstacles(std::vector<Circle> obstacles) {
  check_obstacles(obstacles);
  obstacles_ = std::move(obstacles);
  replan_ = true;
}

void ArbitrationController::set_priors(SemanticPriors priors) {
  HARC_THROW_UNLESS(priors.valid(), priors.width, priors.height, priors.cell_size);
  priors_ = std::move(priors);
}

void ArbitrationController::clear_priors() { priors_.reset(); }

FixStatus ArbitrationController::apply_pose_fix(const PoseFix& fix) {
  return odometry_.apply_fix(fix);
}

void ArbitrationController::reset_pose(Pose2 pose, const Covariance3& covariance) {
  odometry_.reset(pose, covariance);
  track_.clear();
  s_hint_ = -1.0;
}

const ControllerCounters& ArbitrationController::counters() const {
  counters_.refused_readings = odometry_.refused_readings();
  counters_.refused_fixes = odometry_.refused_fixes();
  counters_.disengagements = disengagement_.disengagements();
  counters_.suppressed_in_danger = disengagement_.suppressed_in_danger();
  return counters_;
}

void ArbitrationController::update_accel(double speed, double dt) {
  if (last_speed_ && dt <= config_.max_rate_dt) {
    const double raw = std::clamp((speed - *last_speed_) / dt, -kMaxAccel, kMaxAccel);
    const double tc = config_.accel_time_constant_s;
    accel_ += (tc > 0.0 ? 1.0 - std::exp(-dt / tc) : 1.0) * (raw - accel_);
  } else {
    accel_ = 0.0;  // the first reading, or after a gap: no difference to take
  }
  last_speed_ = speed;
}

void ArbitrationController::plan_around_obstacles(ControllerOutput& out) {
  replan_ = false;
  if (obstacles_.empty()) return;
  const Projection p = project(*reference_, {out.pose.x, out.pose.y}, s_hint_, config_.projection);
  const Detour d = plan_detour(*reference_, out.pose, p.state.s, obstacles_, map_.get(),
                               config_.detour, priors_ ? &*priors_ : nullptr);
  if (d.status == DetourStatus::kDetour) {
    reference_ = *d.path;  // walker → around → the rest of the old reference
    path_class_.reset();
    s_hint_ = 0.0;
    detour_active_ = true;
    ++counters_.detours;
  } else if (d.status == DetourStatus::kBlocked) {
    out.blocked = true;
    ++counters_.blocked;
  }
}

void ArbitrationController::behaviour_map_law(const Projection& projection, double omega_target,
                                              double kappa_at_rest, double dt,
                                              const ControllerInput& in, ControllerOutput& out) {
  // The path's own class changes only as s moves on: classified again every δs (0.1 m) of
  // reference, not every step, so the fallback costs one classifier call per 0.1 m.
  if (auto from_grid = grid_reference_class(grid_.get(), {out.pose.x, out.pose.y},
                                            projection.state.theta, config_.max_heading_mismatch)) {
    out.reference_class = *from_grid;
  } else {
    if (!path_class_ || std::fabs(projection.state.s - path_class_s_) >= kSegmentStep) {
      path_class_ = path_reference_class(*reference_, projection.state.s, classifier_);
      path_class_s_ = projection.state.s;
    }
    out.reference_class = *path_class_;
    out.reference_class.heading = projection.state.theta;
  }
  // No segment travelled yet, no class, or not walking forwards: trust the user. The nets
  // know forward paths only; a segment backed off a wall or shuffled on the spot is outside
  // what they were trained on and would be classified with arbitrary confidence.
  double epsilon = 1.0;
  if (out.reference_class.valid && out.v >= config_.min_speed) {
    if (const std::optional<Segment> segment = segment_from_track(track_)) {
      out.probabilities = classifier_.classify(segment_features(*segment));
      epsilon = out.probabilities[static_cast<std::size_t>(out.reference_class.maneuver)];
      if (config_.confidence == ConfidenceSource::kNeighbourhood) {
        const auto normal = neighbourhood_ ? neighbourhood_->normal_maneuvers(
                                                 {out.pose.x, out.pose.y}, out.pose.theta)
                                           : std::nullopt;
        if (normal) epsilon = normal_confidence(*normal, out.probabilities);
      }
    }
  }
  out.epsilon_raw = epsilon;
  out.epsilon = epsilon_filter_.update(epsilon, dt);
  out.lambda = 1.0 - out.epsilon;
  const double kappa = target_curvature(omega_target, out.v, config_.min_speed, kappa_at_rest);
  const WheelPair target = ackermann_angles(kappa, config_.odometry.geometry);
  out.alpha_target = target;
  WheelPair target_rate;
  if (last_alpha_target_ && dt > 0.0 && dt <= config_.max_rate_dt) {
    target_rate = {(target.right - last_alpha_target_->right) / dt,
                   (target.left - last_alpha_target_->left) / dt};
  }
  last_alpha_target_ = target;
  SteeringState s;
  s.alpha_target = target;
  s.alpha_target_rate = target_rate;
  s.alpha = {in.wheels.alpha[0], in.wheels.alpha[1]};
  s.alpha_rate = {in.alpha_rate[0], in.alpha_rate[1]};
  s.theta_target = projection.state.theta;
  if (config_.direction_reference == DirectionReference::kCell && out.reference_class.from_grid)
    s.theta_target =
        projection.state.theta + wrap_angle(out.reference_class.heading - projection.state.theta);
  s.omega_target = omega_target;
  s.theta = out.pose.theta;
  s.omega = out.omega;
  const SteeringTorque t = arbitration_torque(s, out.lambda, config_.law);
  out.torque = t.tau;
  out.gain_a = t.a;
  out.gain_b = t.b;
  out.clamped = t.clamped;
  out.fault = t.fault;
}

ControllerOutput ArbitrationController::step(const ControllerInput& in, Time now) {
  ++counters_.steps;
  ControllerOutput out;
  out.mode = mode_;
  const double age = seconds(now - in.stamp);
  if (!(age <= config_.stale_after_s) || age < -config_.stale_after_s) {
    out.stale = true;  // no command: the bridge's watchdog takes the drives to zero
    ++counters_.stale;
    out.pose = odometry_.pose();
    return out;
  }
  out.command = true;
  const WheelPair previous_torque = last_torque_;
  last_torque_ = {};  // what this step commands, zero unless a law sets it below
  if (!std::isfinite(in.alpha_rate[0]) || !std::isfinite(in.alpha_rate[1]) ||
      !std::isfinite(in.wheels.alpha[0]) || !std::isfinite(in.wheels.alpha[1])) {
    out.fault = true;
    ++counters_.faults;
    odometry_.update(in.wheels, 0.0);  // counted as refused there too; the pose is kept
    out.pose = odometry_.pose();
    last_alpha_target_.reset();
    return out;
  }
  // A repeated stamp (the same SYNC seen again) moves nothing.
  double dt = 0.0;
  if (!last_stamp_ || in.stamp > *last_stamp_) {
    dt = last_stamp_ ? seconds(in.stamp - *last_stamp_) : 0.0;
    odometry_.update(in.wheels, dt > 0.0 ? dt : config_.stale_after_s);
    last_stamp_ = in.stamp;
  }
  out.pose = odometry_.pose();
  out.v = odometry_.speed();
  out.omega = odometry_.yaw_rate();
  if (dt > 0.0) update_accel(out.v, dt);
  out.accel = accel_;
  if (out.v < -config_.min_speed) track_.clear();  // a segment is forward travel only
  if (track_.empty() || std::hypot(out.pose.x - track_.back().x, out.pose.y - track_.back().y) >=
                            config_.track_spacing) {
    if (track_.size() == kMaxTrackPoses) track_.erase(track_.begin());
    track_.push_back(out.pose);
  }
  const Point2 here{out.pose.x, out.pose.y};
  if (grid_ && grid_->cell_size > 0.0) {
    const double fx = std::floor((here.x - grid_->origin.x) / grid_->cell_size);
    const double fy = std::floor((here.y - grid_->origin.y) / grid_->cell_size);
    if (fx >= 0 && fy >= 0 && fx < grid_->width && fy < grid_->height) {
      out.cell_x = static_cast<int>(fx);
      out.cell_y = static_cast<int>(fy);
    }
  }
  out.in_danger = (map_ && map_->dangerous_at(here)) || (priors_ && priors_->stairs_at(here));

  if (mode_ == ControlMode::kPassive) return out;
  if (!reference_) {
    out.no_reference = true;
    return out;
  }
  if (replan_) plan_around_obstacles(out);
  out.detour_active = detour_active_;

  const Projection projection = project(*reference_, here, s_hint_, config_.projection);
  s_hint_ = projection.state.s;
  out.reference = projection.state;
  out.lateral = projection.lateral;
  // At the reference's end the guidance ends, whatever the lateral offset: past it there is no
  // direction to guide towards, and holding the end heading would push a user who turns back
  // to the goal into whatever lies beyond it.
  if (projection.state.s >= reference_->length() - config_.goal_tolerance) {
    out.at_goal = true;
    return out;
  }
  const double factor = priors_ ? reference_speed_factor(*priors_, here, config_.priors) : 1.0;
  out.omega_target = out.v * factor * projection.state.kappa;

  if (mode_ == ControlMode::kBehaviourMap) {
    behaviour_map_law(projection, out.omega_target, factor * projection.state.kappa, dt, in, out);
  } else {
    BaselineInput b;
    b.theta = out.pose.theta;
    b.omega = out.omega;
    b.theta_target = projection.state.theta;
    b.omega_target = out.omega_target;
    b.lateral = projection.lateral;
    const BaselineTorque t = baseline_torque(b, config_.baseline);
    out.torque = t.tau;
    out.gain_a = t.a;
    out.gain_b = t.b;
    out.clamped = t.clamped;
    out.fault = t.fault;
  }
  if (out.fault) {
    ++counters_.faults;
    out.torque = {};
  }

  OppositionSample o;
  o.heading_error = wrap_angle(projection.state.theta - out.pose.theta);
  o.opposing_power =
      -0.5 * (previous_torque.right * in.alpha_rate[0] + previous_torque.left * in.alpha_rate[1]);
  o.speed = out.v;
  o.in_danger = out.in_danger;
  out.engaged = disengagement_.update(o, now);
  out.opposing = disengagement_.opposing();
  if (!out.engaged) out.torque = {};
  if (mode_ == ControlMode::kBehaviourMap && map_) {
    const ClearanceTorque guard =
        clearance_torque(*map_, out.pose, out.v, out.accel, in.wheels.alpha, in.alpha_rate,
                         config_.odometry.geometry, config_.clearance);
    out.guarded = guard.active;
    if (guard.active) {
      const double limit = config_.law.max_torque_nm;
      out.torque = {std::clamp(guard.torque.right, -limit, limit),
                    std::clamp(guard.torque.left, -limit, limit)};
    }
  }
  last_torque_ = out.torque;
  return out;
}

}  // namespace harc::walker_arbitration
