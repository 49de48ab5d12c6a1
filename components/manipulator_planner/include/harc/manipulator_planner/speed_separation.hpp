#pragma once
// Speed and separation monitoring (SSM) after ISO/TS 15066:2016, clause 5.5.4, formula (1):
// the protective separation distance at the current instant
//
//   S_p = S_h + S_r + S_s + C + Z_d + Z_r
//   S_h = v_h · (T_r + T_s)   the person approaching during the reaction and stopping time
//   S_r = v_r · T_r           the robot moving on during its reaction time
//   S_s = v_r · T_s / 2       the robot's stopping distance (speed falls linearly to 0)
//
// with v_h = 1.6 m/s (ISO 13855's walking speed, the TS's default), v_r the fastest point of
// the arm's capsules (every capsule end point, tool included, at the joint velocity q̇), T_r
// the system's reaction time and T_s = max_j |q̇_j| / b_j the time the arm needs to stop
// with every joint braking at b_j = max(a_j, braking_deceleration) (what TrajectoryExecutor
// does: one time scale for all joints, so the binding joint sets T_s). a_j is the cell's
// planning acceleration (the thesis cell: 80 °/s², URScript's movej default); braking may use
// the arm's stop deceleration (ur_sim's and URScript's stopj: 4 rad/s²), as a UR controller's
// own protective stop does. C (intrusion distance), Z_d (the
// person's position uncertainty) and Z_r (the robot's) are configuration; the numbers and
// why are in docs/manipulator_planner.md.
//
// The speed scale (the reactive layer's output): 1 when the separation d is at least
// S_p + comfort_band_m, 0 (protective stop) at or below S_p, linear in between.
//
// S_p at rest (v_r = 0, T_s = 0) is v_h·T_r + C + Z_d + Z_r: below it the executor stops
// whatever the speed (ssm_time_scale). A forecast planner that keeps less than that from the
// predicted person plans motions the reactive layer stops on, so its clearance is derived
// here (planning_clearance), from the same configuration, not set on its own.
#include "harc/manipulator_planner/arm_model.hpp"

#include <limits>

namespace harc::manipulator_planner {

struct SsmConfig {
  double human_speed_m_s = 1.6;       ///< v_h, ISO/TS 15066 5.5.4 (after ISO 13855)
  double reaction_time_s = 0.1;       ///< T_r: skeleton frame 33 ms + pipeline 33 ms + cycles
  double intrusion_m = 0.0;           ///< C: 0, the limb capsules already hold the body
  double human_uncertainty_m = 0.05;  ///< Z_d: skeleton joint error (Kinect v2 ≈ 2-5 cm)
  double robot_uncertainty_m = 0.01;  ///< Z_r: capsule model and tracking error of the arm
  double comfort_band_m = 0.30;       ///< full speed from S_p + this much separation
  /// b: joint deceleration allowed when braking for the person, rad/s² (stopj's 4 rad/s²);
  /// a joint whose planning acceleration is higher brakes at that instead.
  double braking_deceleration_rad_s2 = 4.0;
  /// Forecast planners keep S_p at rest + this from the predicted person (planning_clearance):
  /// room for the slowdown ramp so a plan the forecast certifies is not slowed to a stop.
  double planning_band_m = 0.05;
  /// Forecast time (s) after which planners and the loop's re-certification keep only
  /// planning_far_margin_m (+inf: S_p-derived margins over the whole horizon, the default).
  double planning_near_s = std::numeric_limits<double>::infinity();
  double planning_far_margin_m = 0.05;
};

/// The parts of S_p, for reports and tests.
struct ProtectiveSeparation {
  double robot_speed_m_s = 0.0;  ///< v_r
  double stopping_time_s = 0.0;  ///< T_s
  double human_term_m = 0.0;     ///< S_h
  double reaction_term_m = 0.0;  ///< S_r
  double stopping_term_m = 0.0;  ///< S_s
  double total_m = 0.0;          ///< S_p
};

/// Fastest Cartesian speed (m/s) of any capsule end point of `arm` at q moving with qd.
double arm_point_speed(const ArmModel& arm, const Joints& q, const Joints& qd);

/// T_s = max_j |qd_j| / max(a_j, braking) (s).
double stopping_time(const JointLimits& limits, const Joints& qd, double braking_rad_s2);

/// S_p and its parts for the arm at q moving with qd.
/// @throws InvalidArgument for a negative or non-finite configuration value
ProtectiveSeparation protective_separation(const ArmModel& arm, const Joints& q, const Joints& qd,
                                           const SsmConfig& config);

/// S_p of an arm at rest: v_h·T_r + C + Z_d + Z_r (m), the separation at or below which the
/// executor's protective stop holds the arm at any speed (ssm_time_scale's A).
/// @throws InvalidArgument for a negative or non-finite configuration value
double protective_separation_at_rest(const SsmConfig& config);

/// The clearance forecast planners (harc, thesis) keep from the predicted person and the loop
/// certifies plans with: protective_separation_at_rest + planning_band_m.
/// @throws InvalidArgument as protective_separation_at_rest, or for a negative band
double planning_clearance(const SsmConfig& config);

/// The reactive layer's speed scale in [0, 1] for separation `separation_m` and S_p.
double ssm_speed_scale(double separation_m, double protective_m, const SsmConfig& config);

/// The scale the executor runs at: the σ ∈ [0, 1] at which the arm, moving at σ·q̇_path
/// (q̇_path: the plan's velocity at full speed), is exactly on the ramp of its own S_p,
///     σ = ssm_speed_scale(d, S_p(q, σ·q̇_path)).
/// S_p(σ) = A + B·σ + K·σ² with A = v_h·T_r + C + Z_d + Z_r, B = v_h·T_s1 + v_r1·T_r,
/// K = v_r1·T_s1/2 (v_r1, T_s1 at σ = 1), so σ is the root of K·σ² + (B + band)·σ = d − A;
/// 0 when d ≤ A (protective stop), 1 when S_p(1) + band ≤ d. A fixed point rather than the
/// ramp at the current speed: that one would chatter (full speed → stop → full speed), since
/// S_p grows with the speed it commands.
double ssm_time_scale(const ArmModel& arm, const Joints& q, const Joints& qd_path,
                      double separation_m, const SsmConfig& config);

}  // namespace harc::manipulator_planner
