#pragma once
// The online arbitration of the FriWalk, one control step at a time (thesis §4.5), as a
// DDS-free core: wheel state in, two steering torques out, time passed in.
//
// Per step (docs/walker_arbitration.md, "Online control"):
//  1. a wheel state older than stale_after_s (50 ms), or stamped ahead of now, gives no
//     command at all (the CAN bridge's watchdog then stops the drives); counted;
//  2. a non-finite angle or rate gives a zero torque and a counted fault;
//  3. odometry (odometry.hpp) integrates the new reading; the track of poses feeds the segment;
//  4. passive mode, no reference, or within goal_tolerance of the reference's end: zero torque;
//  5. after new obstacles or a new reference, plan_detour (obstacle_detour.hpp) and follow
//     the detour when the reference is blocked;
//  6. the projection on the reference (reference_tracking.hpp) gives θ*, κ*, d; with priors,
//     ω* = v · factor(p) · κ* (semantic_priors.hpp), else ω* = v κ*;
//  7. behavioural map: the reference class of the cell; ε from the classifier's probabilities
//     for the segment from odometry — by default the probability that the user's manoeuvre is
//     one people make in the cell's neighbourhood in the user's direction (confidence.hpp),
//     the thesis's p(reference class) where the grid says nothing or with
//     ConfidenceSource::kReferenceClass — (ε = 1 until the walker has travelled one segment,
//     1.1 m, and while not walking forwards), low-passed (epsilon_time_constant_s),
//     λ = 1 − ε, Ackermann targets, Eq. 4.5–4.7 (steering_law.hpp; τ_β gated by λ by
//     default); baseline: baseline.hpp;
//  8. sustained opposition disengages guidance (disengagement.hpp; never in a dangerous
//     cell, from the map's layer or the stairs prior): zero torque while disengaged;
//  9. behavioural-map mode with a map: while the present turn would close in on a wall within
//     the look-ahead (travel from the speed and the low-passed acceleration), the clearance
//     guard's torque (clearance_guard.hpp) replaces the law's, whatever λ and the engagement
//     say (safety, not behaviour), clamped to ±max_torque_nm.
// The classifier is only borrowed: it must outlive the controller.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <harc/base/time.hpp>

#include "harc/walker_arbitration/baseline.hpp"
#include "harc/walker_arbitration/clearance_guard.hpp"
#include "harc/walker_arbitration/confidence.hpp"
#include "harc/walker_arbitration/disengagement.hpp"
#include "harc/walker_arbitration/maneuver.hpp"
#include "harc/walker_arbitration/obstacle_detour.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"
#include "harc/walker_arbitration/odometry.hpp"
#include "harc/walker_arbitration/reference_tracking.hpp"
#include "harc/walker_arbitration/semantic_priors.hpp"
#include "harc/walker_arbitration/steering_law.hpp"

namespace harc::walker_arbitration {

/// The longest reference accepted, m: a whole-path projection (a new reference, a walker
/// outside the window) samples it every 5 cm, ~40 000 evaluations, a few ms.
constexpr double kMaxReferenceLength = 2000.0;
/// The largest acceleration magnitude believed, m/s² (a walker pushed by a person): a raw
/// difference of odometry speeds beyond it (an encoder glitch) is clamped to it.
constexpr double kMaxAccel = 5.0;

/// The values of harc_msgs SetMode (idl/walker.idl).
enum class ControlMode : std::uint8_t { kPassive = 0, kBehaviourMap = 1, kBaseline = 2 };

/// The heading e_β (Eq. 4.6's direction term) steers towards: the reference path's θ* at the
/// projection, or the heading of the cell's matched behaviour entry when the reference class
/// came from the grid (what people do there; the path's θ* elsewhere). The thesis (§4.4.2)
/// takes θ_i^(j) "retrieved from the behavioural map for the current cell j", so kCell is
/// the default; docs/walker_arbitration.md, "A first look at the compliance target".
enum class DirectionReference : std::uint8_t { kPath, kCell };

/// Where ε comes from: kReferenceClass, the thesis's softmax probability of the cell's one
/// reference class; kNeighbourhood (default), the probability of the manoeuvres people make
/// around the walker in its direction (confidence.hpp), kReferenceClass where that has no
/// answer. docs/walker_arbitration.md, "Compliance", has the measured effect of each.
enum class ConfidenceSource : std::uint8_t { kReferenceClass, kNeighbourhood };

struct ControllerConfig {
  OdometryConfig odometry;
  SteeringLawConfig law;
  BaselineConfig baseline;
  DetourConfig detour;
  DisengagementConfig disengagement;
  PriorConfig priors;
  ClearanceGuardConfig clearance;
  ProjectionWindow projection;
  double stale_after_s = 0.05;
  double min_speed = 0.05;                 ///< m/s: below, κ* is used instead of ω*/v
  double max_heading_mismatch = M_PI / 4;  ///< reference_class's bound
  double track_spacing = 0.02;             ///< m between the poses kept for the segment
  double goal_tolerance = 0.3;             ///< m
  double max_rate_dt = 0.2;                ///< s: a longer gap does not difference α*
  DirectionReference direction_reference = DirectionReference::kCell;
  ConfidenceSource confidence = ConfidenceSource::kNeighbourhood;
  NeighbourhoodConfig neighbourhood;
  double epsilon_time_constant_s = 0.5;  ///< T of the low-pass on ε (0: none)
  /// T of the low-pass on the walker's acceleration (the clearance guard's Eq. C4), s.
  double accel_time_constant_s = 0.2;
};

struct ControllerInput {
  Time stamp;  ///< of the SYNC the wheel values follow
  WheelReading wheels;
  std::array<double, 2> alpha_rate{};  ///< rad/s, right, left
};

struct ControllerOutput {
  bool command = false;  ///< false: send nothing this step (stale input)
  WheelPair torque;      ///< N·m, finite, within ±max_torque_nm
  ControlMode mode = ControlMode::kPassive;
  double epsilon = 1.0, lambda = 0.0;  ///< ε after the low-pass, λ = 1 − ε
  double epsilon_raw = 1.0;            ///< this step's ε before it
  std::array<double, kManeuverCount> probabilities{};
  double gain_a = 0.0, gain_b = 0.0;  ///< the gains of this step's law
  ReferenceClass reference_class;
  CurveState reference;  ///< the projection: s, x, y, θ*, κ*
  double lateral = 0.0;  ///< d, m
  double omega_target = 0.0;
  WheelPair alpha_target;
  Pose2 pose;  ///< odometry, map frame
  double v = 0.0, omega = 0.0;
  double accel = 0.0;            ///< m/s², from odometry's speed, low-passed, within ±kMaxAccel
  int cell_x = -1, cell_y = -1;  ///< behaviour grid cell (−1 outside or without a grid)
  // flags
  bool stale = false, fault = false, no_reference = false, at_goal = false;
  bool engaged = true, opposing = false, in_danger = false, detour_active = false, blocked = false,
       clamped = false;
  bool guarded = false;  ///< the clearance guard's torque replaced the law's this step
};

struct ControllerCounters {
  std::uint64_t steps = 0, stale = 0, faults = 0, detours = 0, blocked = 0;
  std::uint64_t disengagements = 0, suppressed_in_danger = 0;
  std::uint64_t refused_readings = 0, refused_fixes = 0;
};

class ArbitrationController {
 public:
  /// `map` and `grid` may be null (no dangerous layer / map checks; reference classes from
  /// the path itself). @throws InvalidArgument for a config out of range.
  ArbitrationController(const ControllerConfig& config, const ManeuverClassifier& classifier,
                        std::shared_ptr<const BehaviourGrid> grid = nullptr,
                        std::shared_ptr<const OccupancyMap> map = nullptr, Pose2 start = {});

  void set_mode(ControlMode mode);
  ControlMode mode() const { return mode_; }
  /// The reference from the current pose to the goal (the caller plans it).
  /// @throws InvalidArgument for one longer than kMaxReferenceLength.
  void set_reference(ClothoidSpline reference);
  void clear_reference();
  const std::optional<ClothoidSpline>& reference() const { return reference_; }
  /// @throws InvalidArgument for more than kMaxObstacles or a non-finite/negative circle.
  void set_obstacles(std::vector<Circle> obstacles);
  /// An invalid grid (SemanticPriors::valid) is refused: InvalidArgument.
  void set_priors(SemanticPriors priors);
  void clear_priors();
  FixStatus apply_pose_fix(const PoseFix& fix);
  void reset_pose(Pose2 pose, const Covariance3& covariance);

  ControllerOutput step(const ControllerInput& input, Time now);

  const ControllerCounters& counters() const;
  const Odometry& odometry() const { return odometry_; }

 private:
  void plan_around_obstacles(ControllerOutput& out);
  void update_accel(double speed, double dt);
  void behaviour_map_law(const Projection& projection, double omega_target, double kappa_at_rest,
                         double dt, const ControllerInput& in, ControllerOutput& out);

  ControllerConfig config_;
  const ManeuverClassifier& classifier_;
  std::shared_ptr<const BehaviourGrid> grid_;
  std::shared_ptr<const OccupancyMap> map_;
  Odometry odometry_;
  DisengagementMonitor disengagement_;
  ConfidenceFilter epsilon_filter_;
  std::optional<NeighbourhoodIndex> neighbourhood_;  ///< with a grid
  ControlMode mode_ = ControlMode::kPassive;
  std::optional<ClothoidSpline> reference_;
  std::vector<Circle> obstacles_;
  std::optional<SemanticPriors> priors_;
  bool replan_ = false;
  bool detour_active_ = false;
  double s_hint_ = -1.0;
  std::optional<ReferenceClass> path_class_;  ///< the fallback class, at path_class_s_
  double path_class_s_ = 0.0;
  std::vector<Pose2> track_;
  std::optional<Time> last_stamp_;
  std::optional<WheelPair> last_alpha_target_;
  WheelPair last_torque_;
  std::optional<double> last_speed_;  ///< odometry's speed at the last new reading
  double accel_ = 0.0;                ///< low-passed, m/s²
  mutable ControllerCounters counters_;
};

}  // namespace harc::walker_arbitration
