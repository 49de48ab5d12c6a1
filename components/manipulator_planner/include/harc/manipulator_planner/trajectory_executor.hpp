#pragma once
// Follows a Trajectory under the reactive layer (speed_separation.hpp): the trajectory's own
// time τ advances at a rate σ = dτ/dt ∈ [0, 1] that tracks the SSM speed scale, so the arm
// stays on the planned path and only its timing stretches (time scaling).
//
// Limits: the commanded velocity is q'(τ)·σ, within the speed limits because the trajectory
// is (|q'| ≤ v_max) and σ ≤ 1. The acceleration is q̈ = q'(τ)·σ̇ + q''(τ)·σ²; each step picks
// the σ̇ closest to the one that reaches the target scale in one step among those with
// |q̈_j| ≤ a_j for every joint when speeding up (the planning acceleration) and ≤
// max(a_j, SsmConfig::braking_deceleration_rad_s2) when slowing down, so protective stops
// included the motion stays within those limits (a trajectory within its limits leaves the
// set non-empty: σ̇ = 0 satisfies it). Every joint speed then falls at up to the braking
// deceleration, which is the stopping time T_s that S_p assumes.
//
// The target scale is ssm_time_scale() (the speed at which the arm sits on the ramp of its own
// S_p). After a protective stop (scale 0) the arm stays stopped until the scale is back above
// resume_scale, so a person standing at the edge of S_p does not make it start and stop.
//
// Counted: protective stops (the scale reaches 0 while following) and slowdowns (it falls
// below 0.9 after having been 1).
//
// Schedule: a plan is timed against the predicted person, so its waits are on the clock.
// Trajectory::start is the clock time of τ = 0; the executor keeps its own clock (the `now`
// given to follow(), advanced by each step's dt). While the plan holds still (a stationary
// segment: both knots at the same configuration, at rest) τ advances with the clock and, when
// the arm is behind schedule (τ < clock − start, after SSM slowed the motion or the plan was
// adopted late), catches up inside that wait, never past its end: position stays continuous
// and the motion after the wait starts no earlier than planned. schedule_lag_s() is what is
// left behind after that.
//
// Retreat: retreat() follows a trajectory that moves the arm away from the person
// (retreat.hpp) without the reactive layer's scale: inside S_p that scale is 0, and backing
// away is the point. halt() still stops it; it ends at the trajectory's end.
//
// Continuity: splice() replaces the plan after a junction τ_j ≥ τ with another that starts
// where the current one is at τ_j, keeping τ and σ: the commanded position and velocity are
// those the old plan would have given (continuous; a rest-to-rest junction is at rest).
#include "harc/manipulator_planner/motion_planner.hpp"
#include "harc/manipulator_planner/speed_separation.hpp"

#include <cstdint>
#include <optional>

namespace harc::manipulator_planner {

struct ExecutorStep {
  Joints q{};                       ///< the setpoint to command now, rad
  Joints qd{};                      ///< its velocity, rad/s
  double ssm_scale = 1.0;           ///< the reactive layer's scale this step
  double time_scale = 0.0;          ///< σ after this step
  ProtectiveSeparation protective;  ///< S_p at the state before this step
  bool finished = false;            ///< the trajectory's end is reached, arm at rest
};

struct ExecutorCounters {
  std::int64_t protective_stops = 0;
  std::int64_t slowdowns = 0;
  std::int64_t retreats = 0;  ///< retreat() calls
};

class TrajectoryExecutor {
 public:
  /// Keeps a reference to `arm`, which must outlive the executor.
  TrajectoryExecutor(const ArmModel& arm, SsmConfig config, double resume_scale = 0.1);

  /// Starts following `trajectory` from its τ = 0 at the current time scale (a trajectory
  /// that starts at rest may start at once; one that does not is entered with σ = 0).
  /// `now`: the clock at this call (default: trajectory.start, i.e. on schedule).
  /// @throws InvalidArgument for an empty trajectory or non-increasing knot times
  void follow(Trajectory trajectory, std::optional<Time> now = std::nullopt);
  /// Follows `trajectory` (starting at rest, where the arm is) as a retreat: at full time
  /// scale whatever the separation, see above. @throws InvalidArgument as follow()
  void retreat(Trajectory trajectory, Time now);
  /// Keeps the current plan up to τ = `junction` (≥ progress_s()) and continues with
  /// `continuation` from there: its knot t = 0 is executed at τ = junction, its `start` is the
  /// clock time planned for that instant. Keeps τ and σ.
  /// @throws InvalidArgument when not following, for a junction behind τ or past the plan's
  ///         end, an empty or non-increasing continuation, or one that does not start at the
  ///         plan's position and velocity at the junction (1e-6 rad, 1e-6 rad/s)
  void splice(double junction, const Trajectory& continuation);
  /// Slows to a stop on the current path (at the acceleration limits) and stays there; the
  /// caller may follow() a new trajectory from the stopped position once stopped().
  void halt() { halting_ = true; }
  /// Holds `q` with no trajectory (start-up, after a stop of commanding).
  void hold(const Joints& q);

  /// One control step of `dt` s with the current separation between the arm (at the last
  /// setpoint) and the person; +inf when there is no person. `max_scale` caps σ's target
  /// further (1 = no cap).
  /// @pre dt > 0
  ExecutorStep step(double dt, double separation_m, double max_scale = 1.0);

  bool following() const { return trajectory_.has_value(); }
  bool retreating() const { return retreating_; }
  bool stopped() const { return time_scale_ == 0.0 || !trajectory_; }
  double progress_s() const { return tau_; }
  double time_scale() const { return time_scale_; }
  /// The clock (follow()'s `now` plus every step's dt).
  Time clock() const { return clock_; }
  /// How far the arm is behind the plan's schedule now, s (0 = on time; ≥ 0 while following).
  double schedule_lag_s() const;
  const Joints& setpoint() const { return q_; }
  const Joints& setpoint_velocity() const { return qd_; }
  const std::optional<Trajectory>& trajectory() const { return trajectory_; }
  const ExecutorCounters& counters() const { return counters_; }

 private:
  const ArmModel& arm_;
  SsmConfig config_;
  std::optional<Trajectory> trajectory_;
  double tau_ = 0.0;
  double time_scale_ = 0.0;
  double resume_scale_;
  bool in_protective_stop_ = false;
  bool slowdown_armed_ = true;
  bool halting_ = false;
  bool retreating_ = false;
  Time clock_{};
  Joints q_{}, qd_{};
  ExecutorCounters counters_;
};

}  // namespace harc::manipulator_planner
