#include "harc/walker_can_sim/simulated_user.hpp"

#include "harc/walker_arbitration/steering_law.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace harc::walker_can_sim {

using walker_arbitration::wrap_angle;

const char* to_string(UserBehaviour behaviour) {
  switch (behaviour) {
    case UserBehaviour::kCompliant: return "compliant";
    case UserBehaviour::kDeviating: return "deviating";
    case UserBehaviour::kOpposing: return "opposing";
  }
  return "?";
}

UserBehaviour parse_user_behaviour(const std::string& text) {
  if (text == "compliant") return UserBehaviour::kCompliant;
  if (text == "deviating") return UserBehaviour::kDeviating;
  if (text == "opposing") return UserBehaviour::kOpposing;
  throw InvalidArgument("user behaviour '" + text + "': expected compliant, deviating or opposing");
}

const char* to_string(UserPhase phase) {
  switch (phase) {
    case UserPhase::kIdle: return "idle";
    case UserPhase::kWalking: return "walking";
    case UserPhase::kOpposing: return "opposing";
    case UserPhase::kBackingOff: return "backing off";
    case UserPhase::kArrived: return "arrived";
  }
  return "?";
}

UserParams UserParams::for_behaviour(UserBehaviour behaviour) {
  UserParams p;
  if (behaviour == UserBehaviour::kDeviating) {
    // Drifts across the lane and cuts corners: a weak wall preference, a long smoothing
    // window and look-ahead, a wide drifting offset; gives way less.
    p.planner.preferred_clearance_m = 0.7;
    p.planner.wall_aversion = 1.5;
    p.route.smoothing_m = 1.6;
    p.route.offset_min_m = 0.15;
    p.route.offset_max_m = 0.35;
    p.route.drift_sigma_m = 0.25;
    p.route.drift_length_m = 4.0;
    p.lookahead_m = 1.5;
    p.yield = 0.5;
  }
  return p;
}

namespace {
double distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }
}  // namespace

SimulatedUser::SimulatedUser(UserBehaviour behaviour, UserParams params,
                             const WorldParams& geometry, std::uint64_t seed)
    : behaviour_(behaviour),
      params_(std::move(params)),
      wheelbase_(geometry.wheelbase),
      track_(geometry.track),
      rng_(seed) {
  HARC_THROW_UNLESS(params_.lookahead_m > 0.0 && params_.reaction_s > 0.0 &&
                        params_.feel_torque > 0.0 && params_.speed_time_s > 0.0,
                    params_.lookahead_m, params_.reaction_s, params_.feel_torque,
                    params_.speed_time_s);
  std::normal_distribution<double> speed(params_.speed_mean, params_.speed_spread);
  v_pref_ = std::clamp(speed(rng_), params_.speed_min, params_.speed_max);
}

RouteStatus SimulatedUser::set_goal(const OccupancyMap& map, const Pose2& pose, const Pose2& goal) {
  map_ = &map;
  goal_ = goal;
  // Each goal is a new trip: an opposing user fights once on it, for a length of its own
  // (drawn for every kind of user, so that the kinds share their draws).
  std::uniform_real_distribution<double> fight(params_.fight_min_s, params_.fight_max_s);
  fight_s_ = fight(rng_);
  fight_started_.reset();
  fought_ = false;
  replanned_at_ = -std::numeric_limits<double>::infinity();
  return plan(pose);
}

RouteStatus SimulatedUser::plan(const Pose2& from) {
  route_.clear();
  centre_line_.clear();
  progress_ = 0;
  const Point2 start{from.x, from.y}, goal{goal_->x, goal_->y};
  const GridRoute grid = plan_grid_route(*map_, start, goal, params_.planner);
  if (grid.status != RouteStatus::kFound) {
    intent_.phase = UserPhase::kIdle;
    return grid.status;
  }
  ShapedRoute shaped = shape_route(*map_, grid, start, goal, params_.planner, params_.route, rng_);
  route_ = std::move(shaped.points);
  centre_line_ = std::move(shaped.centre_line);
  intent_.phase = UserPhase::kWalking;
  return RouteStatus::kFound;
}

Point2 SimulatedUser::pursuit_target(const Pose2& pose, double lookahead) {
  const Point2 p{pose.x, pose.y};
  // The nearest route point a few metres ahead of the last one: progress only grows, so a
  // route that comes back near itself is not short-cut.
  const std::size_t window = std::min(route_.size(), progress_ + 40);
  for (std::size_t i = progress_ + 1; i < window; ++i) {
    if (distance(route_[i], p) < distance(route_[progress_], p)) progress_ = i;
  }
  double ahead = 0.0;
  for (std::size_t i = progress_; i + 1 < route_.size(); ++i) {
    ahead += distance(route_[i], route_[i + 1]);
    if (ahead >= lookahead) return route_[i + 1];
  }
  return route_.back();
}

double SimulatedUser::hand(int i, const UserObservation& obs, bool fighting) const {
  const double felt = felt_[i];
  const double grip =
      fighting ? 1.0 : 1.0 - params_.yield * std::min(1.0, std::fabs(felt) / params_.feel_torque);
  const double counter = fighting ? params_.fight_share * felt : 0.0;
  const double tau = grip * (params_.stiffness * (intent_.alpha_wanted[i] - obs.alpha[i]) -
                             params_.damping * obs.alpha_rate[i]) -
                     counter;
  return std::clamp(tau, -params_.hand_max, params_.hand_max);
}

UserAction SimulatedUser::act(const UserObservation& obs, double dt) {
  HARC_THROW_UNLESS(dt > 0.0, dt);
  UserAction action;
  const double lag = 1.0 - std::exp(-dt / params_.reaction_s);
  for (int i = 0; i < 2; ++i) felt_[i] += lag * (obs.motor_torque[i] - felt_[i]);
  const double decay = std::exp(-dt / params_.speed_time_s);
  std::normal_distribution<double> unit(0.0, 1.0);
  fluctuation_ =
      decay * fluctuation_ + params_.speed_sigma * std::sqrt(1.0 - decay * decay) * unit(rng_);

  if (intent_.phase == UserPhase::kIdle || intent_.phase == UserPhase::kArrived || !goal_) {
    speed_ = 0.0;
    intent_.speed_wanted = 0.0;
    return action;  // hands off the handles
  }
  // Pushed into a wall: back off, then plan again from here.
  if (obs.in_contact && intent_.phase != UserPhase::kBackingOff) {
    intent_.phase = UserPhase::kBackingOff;
    backoff_until_ = obs.t + params_.backoff_s;
    speed_ = 0.0;
  }
  if (intent_.phase == UserPhase::kBackingOff) {
    if (obs.t >= backoff_until_) {
      if (plan(obs.pose) != RouteStatus::kFound) return action;
    } else {
      intent_.alpha_wanted[0] = intent_.alpha_wanted[1] = 0.0;
      intent_.speed_wanted = params_.backoff_speed;
      speed_ = std::max(params_.backoff_speed, speed_ - params_.accel * dt);
      action.speed = speed_;
      for (int i = 0; i < 2; ++i) action.hand_torque[i] = hand(i, obs, false);
      return action;
    }
  }
  const double to_goal = std::hypot(goal_->x - obs.pose.x, goal_->y - obs.pose.y);
  if (to_goal <= params_.goal_tolerance_m) {
    intent_.phase = UserPhase::kArrived;
    speed_ = 0.0;
    intent_.speed_wanted = 0.0;
    return action;
  }

  // Steering: pure pursuit (Eq. U4) and Ackermann's caster angles (Eq. U5).
  const double lookahead =
      std::max(params_.lookahead_min_m,
               params_.lookahead_m * std::min(1.0, obs.clearance / params_.tight_clearance_m));
  intent_.target = pursuit_target(obs.pose, lookahead);
  // Taken far from their route (by the guidance, say), a person picks a new way from where
  // they are rather than heading back to the old one.
  const Point2 here{obs.pose.x, obs.pose.y};
  if (distance(route_[progress_], here) > params_.replan_distance_m &&
      obs.t - replanned_at_ >= params_.replan_interval_s) {
    replanned_at_ = obs.t;
    if (plan(obs.pose) != RouteStatus::kFound) return action;
    intent_.target = pursuit_target(obs.pose, lookahead);
  }
  const double eta = wrap_angle(
      std::atan2(intent_.target.y - obs.pose.y, intent_.target.x - obs.pose.x) - obs.pose.theta);
  const double kappa_max = std::tan(params_.alpha_max) / wheelbase_;
  double kappa =
      std::fabs(eta) > M_PI / 2 ? std::copysign(kappa_max, eta) : 2.0 * std::sin(eta) / lookahead;
  kappa = std::clamp(kappa, -kappa_max, kappa_max);
  intent_.curvature = kappa;
  // Eq. U5 with the quadrant kept past |κ| W/2 = 1 (the turning centre between the casters,
  // reachable at full lock): the plain atan flipped the inner caster's sign there, so a user
  // steering hard left turned the walker right (route 3 of the department floor).
  walker_arbitration::WalkerGeometry geometry;
  geometry.wheelbase = wheelbase_;
  geometry.front_track = track_;
  geometry.max_steering = params_.alpha_max;
  const walker_arbitration::WheelPair casters =
      walker_arbitration::ackermann_angles(kappa, geometry);
  intent_.alpha_wanted[0] = casters.right;
  intent_.alpha_wanted[1] = casters.left;

  // The opposing user's fight: from the first clear push, for fight_s_, then not again on
  // this trip.
  const double push = 0.5 * (felt_[0] + felt_[1]);
  if (behaviour_ == UserBehaviour::kOpposing && !fought_ && !fight_started_ &&
      std::fabs(push) > 0.5 * params_.feel_torque) {
    fight_started_ = obs.t;
  }
  const bool fighting = fight_started_ && !fought_;
  if (fighting && obs.t - *fight_started_ >= fight_s_) fought_ = true;
  intent_.phase = fighting && !fought_ ? UserPhase::kOpposing : UserPhase::kWalking;
  if (intent_.phase == UserPhase::kOpposing) {
    const double bias = -std::copysign(params_.opposing_bias, push) *
                        std::min(1.0, std::fabs(push) / params_.feel_torque);
    for (double& a : intent_.alpha_wanted)
      a = std::clamp(a + bias, -params_.alpha_max, params_.alpha_max);
  }

  // Speed (Eq. U7).
  double wanted = v_pref_ * (1.0 + fluctuation_);
  wanted = std::min(wanted, std::sqrt(params_.lateral_accel / std::max(1e-6, std::fabs(kappa))));
  wanted = std::min(wanted, std::max(0.1, std::sqrt(2.0 * params_.stop_decel * to_goal)));
  wanted *= std::max(0.25, std::cos(std::min(std::fabs(eta), M_PI / 2)));
  intent_.speed_wanted = wanted;
  speed_ = std::clamp(wanted, speed_ - params_.accel * dt, speed_ + params_.accel * dt);
  action.speed = speed_;
  for (int i = 0; i < 2; ++i)
    action.hand_torque[i] = hand(i, obs, intent_.phase == UserPhase::kOpposing);

  // Where the user is across their lane: signed distance from the centre line, left > 0.
  if (centre_line_.size() >= 2) {
    std::size_t best = 0;
    const Point2 p{obs.pose.x, obs.pose.y};
    for (std::size_t i = 1; i < centre_line_.size(); ++i)
      if (distance(centre_line_[i], p) < distance(centre_line_[best], p)) best = i;
    const std::size_t a = best == 0 ? 0 : best - 1, b = std::min(best + 1, centre_line_.size() - 1);
    const double tx = centre_line_[b].x - centre_line_[a].x,
                 ty = centre_line_[b].y - centre_line_[a].y;
    const double norm = std::max(1e-9, std::hypot(tx, ty));
    intent_.lane_offset_m =
        (tx * (p.y - centre_line_[best].y) - ty * (p.x - centre_line_[best].x)) / norm;
  }
  return action;
}

}  // namespace harc::walker_can_sim
