#pragma once
// What the simulated walker's rear wheels roll on. WalkerSim asks its body, once per physics
// step, how far the walker actually got: a body in a world (walker_world.hpp) stops it at a
// wall, so the encoders report the motion the truth pose made and never a wheel spinning on.
// Without a body the walker rolls freely (the CAN-only simulator).
namespace harc::walker_can_sim {

/// The bicycle model's yaw rate about the rear axle: the two casters' mean tangent sets the
/// turn, ω = v (tan α_r + tan α_l) / (2 L) (docs/walker_sim.md, Eq. W1). v in m/s, angles in
/// rad (positive counter-clockwise), wheelbase L in m; ω in rad/s.
double bicycle_yaw_rate(double v, double alpha_right, double alpha_left, double wheelbase);

class WalkerBody {
 public:
  virtual ~WalkerBody() = default;
  /// Moves the body for `dt` s at the user's speed `v` (m/s) and yaw rate `yaw_rate` (rad/s)
  /// and returns the speed it actually travelled at (|result| ≤ |v|, same sign).
  virtual double move(double v, double yaw_rate, double dt) = 0;
};

}  // namespace harc::walker_can_sim
