#pragma once
// The simulated person pushing the walker (docs/walker_sim.md, "The user"), after the three
// kinds of user of the thesis's ch. 4 study: compliant (walks to the goal along a route a
// person would take and gives way to the guidance), deviating (drifts from the lane, cuts
// corners, gives way less) and opposing (fights the guidance for a while after first feeling
// it, then gives in). Seeded: the same seed, goal and inputs give the same actions.
//
// Route: the user's own (user_route.hpp: grid A* with a clearance cost, smoothing, a lane
// offset), never the arbitration's.
// Steering: pure pursuit on the rear-axle centre with look-ahead ℓ_d: the target point lies ℓ_d
// ahead along the route from the nearest point; η is its bearing in the body frame and
// κ = 2 sin η / ℓ_d (Eq. U4; |η| > π/2: the tightest turn to its side). Where it is tight a
// person looks closer and steers more precisely: ℓ_d = max(ℓ_min, ℓ₀ min(1, c / c_tight)),
// c the walker's clearance now. Each caster's wanted
// angle is Ackermann's, α*_r = atan2(L κ, 1 + κ W/2), α*_l = atan2(L κ, 1 − κ W/2) (Eq. U5),
// limited to ±alpha_max.
// Hands: on each caster τ_h = s (k (α* − α) − d α̇) − c τ̃ (Eq. U6), limited to ±hand_max,
// where τ̃ is the motor torque the user feels (first-order lag, reaction time t_r), the
// grip s = 1 − Y min(1, |τ̃| / τ_feel) loosens under a push by the yield Y, and c is the
// counter-torque share: 0, except while an opposing user fights (c = fight_share, and α*
// biased by opposing_bias against the push).
// Speed: v* = v_pref (1 + f) with f an Ornstein–Uhlenbeck fluctuation in time (σ_v, t_v),
// limited by the comfort of lateral acceleration v ≤ √(a_lat / |κ|), by the stop at the goal
// v ≤ √(2 a_stop d_goal), slowed to a walk while the heading is far off (cos η); reached at
// a rate of at most accel (Eq. U7). Within goal_tolerance of the goal the user stops.
// Contact: pushed into a wall, the user backs off (backoff_speed for backoff_s) and plans
// again from where they stand; so they do when taken farther than replan_distance_m from
// their route.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "harc/walker_can_sim/user_route.hpp"
#include "harc/walker_can_sim/walker_world.hpp"

namespace harc::walker_can_sim {

enum class UserBehaviour : std::uint8_t { kCompliant = 0, kDeviating = 1, kOpposing = 2 };
const char* to_string(UserBehaviour behaviour);
/// "compliant" | "deviating" | "opposing". @throws InvalidArgument otherwise.
UserBehaviour parse_user_behaviour(const std::string& text);

enum class UserPhase : std::uint8_t {
  kIdle = 0,  ///< no goal, or no route to it
  kWalking = 1,
  kOpposing = 2,  ///< an opposing user fighting the guidance
  kBackingOff = 3,
  kArrived = 4,
};
const char* to_string(UserPhase phase);

struct UserParams {
  GridPlannerParams planner;
  RouteShapeParams route;
  double lookahead_m = 0.9;        ///< ℓ₀, Eq. U4
  double lookahead_min_m = 0.5;    ///< ℓ_min
  double tight_clearance_m = 0.4;  ///< c_tight
  double alpha_max = 1.2;          ///< rad
  double stiffness = 2.0;          ///< k, N·m/rad, Eq. U6
  double damping = 0.25;           ///< d, N·m·s/rad
  double hand_max = 3.0;           ///< N·m
  double reaction_s = 0.15;        ///< t_r
  double feel_torque = 0.3;        ///< τ_feel, N·m
  double yield = 0.8;              ///< Y
  double speed_mean = 0.8;         ///< v_pref drawn from N(speed_mean, speed_spread) ...
  double speed_spread = 0.08;
  double speed_min = 0.5, speed_max = 1.1;  ///< ... within these, m/s
  double speed_sigma = 0.06;                ///< σ_v, relative
  double speed_time_s = 3.0;                ///< t_v
  double lateral_accel = 0.5;               ///< a_lat, m/s²
  double stop_decel = 0.4;                  ///< a_stop, m/s²
  double accel = 0.5;                       ///< m/s²
  double goal_tolerance_m = 0.3;
  double backoff_speed = -0.2;  ///< m/s
  double backoff_s = 1.5;
  /// Farther than this from the nearest point of their route, the user plans a new one from
  /// where they stand (at most once per replan_interval_s).
  double replan_distance_m = 1.5;
  double replan_interval_s = 2.0;
  // Opposing users only: on each trip (goal) the fight starts when the felt push first
  // exceeds feel_torque/2 and lasts a time drawn from [fight_min_s, fight_max_s].
  double fight_share = 1.0;
  double opposing_bias = 0.25;  ///< rad
  double fight_min_s = 3.0, fight_max_s = 6.0;

  /// The parameters of one kind of user (docs/walker_sim.md, table "Users").
  static UserParams for_behaviour(UserBehaviour behaviour);
};

/// What the user senses at an instant.
struct UserObservation {
  double t = 0.0;                       ///< s
  Pose2 pose;                           ///< rear-axle centre, map frame
  double alpha[2] = {0.0, 0.0};         ///< right, left, rad
  double alpha_rate[2] = {0.0, 0.0};    ///< rad/s
  double motor_torque[2] = {0.0, 0.0};  ///< the guidance on the casters, N·m
  bool in_contact = false;
  double clearance = 1e9;  ///< the walker's clearance to walls, m (what the user sees)
};

struct UserAction {
  double speed = 0.0;                  ///< pushing speed, m/s
  double hand_torque[2] = {0.0, 0.0};  ///< right, left, N·m
};

/// What the user intends, for the truth topic and plots.
struct UserIntent {
  UserPhase phase = UserPhase::kIdle;
  Point2 target;           ///< the pure-pursuit point
  double curvature = 0.0;  ///< κ of Eq. U4, 1/m
  double alpha_wanted[2] = {0.0, 0.0};
  double speed_wanted = 0.0;   ///< v* of Eq. U7
  double lane_offset_m = 0.0;  ///< signed distance from the route's unshifted centre line
};

class SimulatedUser {
 public:
  /// @param geometry the walker's wheelbase and track (the footprint is not used).
  SimulatedUser(UserBehaviour behaviour, UserParams params, const WorldParams& geometry,
                std::uint64_t seed);

  /// Plans the user's own route from `pose` to `goal` on `map` (kept by reference until the
  /// next goal). Returns the planner's status; not found leaves the user idle.
  RouteStatus set_goal(const OccupancyMap& map, const Pose2& pose, const Pose2& goal);
  /// The action for the next dt seconds. dt > 0.
  UserAction act(const UserObservation& obs, double dt);

  UserBehaviour behaviour() const { return behaviour_; }
  const UserParams& params() const { return params_; }
  const UserIntent& intent() const { return intent_; }
  const std::vector<Point2>& route() const { return route_; }
  /// The planner's unshifted, smoothed centre line (for plots and the lane offset).
  const std::vector<Point2>& centre_line() const { return centre_line_; }
  std::optional<Pose2> goal() const { return goal_; }
  bool arrived() const { return intent_.phase == UserPhase::kArrived; }

 private:
  RouteStatus plan(const Pose2& from);
  Point2 pursuit_target(const Pose2& pose, double lookahead);
  double hand(int i, const UserObservation& obs, bool fighting) const;

  UserBehaviour behaviour_;
  UserParams params_;
  double wheelbase_, track_;
  std::mt19937_64 rng_;
  const OccupancyMap* map_ = nullptr;
  std::optional<Pose2> goal_;
  std::vector<Point2> route_, centre_line_;
  std::size_t progress_ = 0;
  double v_pref_ = 0.8;
  double fluctuation_ = 0.0;
  double speed_ = 0.0;
  double felt_[2] = {0.0, 0.0};
  double fight_s_ = 0.0;  ///< drawn fight length
  std::optional<double> fight_started_;
  bool fought_ = false;  ///< an opposing user fights once per trip, then gives in
  double backoff_until_ = -1.0;
  double replanned_at_ = 0.0;
  UserIntent intent_;
};

}  // namespace harc::walker_can_sim
