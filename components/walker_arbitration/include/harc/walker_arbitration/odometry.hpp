#pragma once
// Dead-reckoning odometry of the FriWalk from its rear wheel encoders and front steering
// angles, with an optional external pose fix (ArUco markers, a localiser) blended in.
//
// Motion (Eq. 4.1, the unicycle, integrated at the step's mid heading for second order):
//   Δs = (Δs_r + Δs_l)/2,   Δs_i = 2π r Δticks_i / counts_per_rev      (rear wheels)
//   Δθ = w Δθ_steer + (1 − w) Δθ_rear,
//   Δθ_rear  = (Δs_r − Δs_l) / track_rear                               (differential drive)
//   Δθ_steer = Δs (tan α_r + tan α_l) / (2 wheelbase)                   (bicycle model)
//   x⁺ = x + Δs cos(θ + Δθ/2),  y⁺ = y + Δs sin(θ + Δθ/2),  θ⁺ = θ + Δθ
// The bicycle model is the one tools/sim/walker_can (WalkerSim::advance) drives the rear
// wheels with, so both yaw estimates agree with the simulator; w blends them because their
// errors are independent (rear wheel slip versus caster angle errors).
//
// Covariance (x, y, θ): P⁺ = F P Fᵀ + Q with F the Jacobian of the step and
// Q = diag(σ_d² |Δs|, σ_d² |Δs|, σ_θ² |Δs|) (noise growing with the distance travelled).
// A pose fix z with covariance R is a Kalman update of the full state:
//   y = z − x (θ wrapped),  S = P + R,  K = P S⁻¹,  x⁺ = x + K y,  P⁺ = (I − K) P,
// refused (and counted) when R is not finite and symmetric positive definite or when the
// innovation fails the gate yᵀ S⁻¹ y ≤ fix_gate (a χ² bound with 3 degrees of freedom).
//
// Every input is bounded: a reading with a non-finite angle, or moving a wheel further than
// max_step_m in one step, is refused and counted, and the pose is left alone.

#include <array>
#include <cstdint>

#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

/// The walker's physical model; defaults are tools/sim/walker_can's WalkerSimParams.
struct WalkerGeometry {
  double wheelbase = 0.6;     ///< m, rear axle to the front casters' axis
  double rear_track = 0.55;   ///< m, between the rear wheels
  double front_track = 0.55;  ///< m, between the front casters (Ackermann's W)
  double wheel_radius = 0.1;  ///< m, rear wheels
  double encoder_counts_per_rev = 4096.0;
  double max_steering = 1.5;  ///< rad, the casters' hard stops
};

/// Index 0 = right, 1 = left, as in the CAN bridge (harc::can::WheelValues).
struct WheelReading {
  std::array<std::int64_t, 2> ticks{};  ///< rear encoders, accumulated counts
  std::array<double, 2> alpha{};        ///< front steering angles, rad (CCW positive)
};

/// Row-major over (x, y, θ).
using Covariance3 = std::array<double, 9>;

struct PoseFix {
  Pose2 pose;
  Covariance3 covariance{};
};

struct OdometryConfig {
  WalkerGeometry geometry;
  double steering_yaw_weight = 0.5;  ///< w above, in [0, 1]
  double max_step_m = 0.1;           ///< per wheel and step: 10 m/s at 100 Hz
  double distance_noise = 0.02;      ///< σ_d, m per √m
  double heading_noise = 0.02;       ///< σ_θ, rad per √m
  double fix_gate = 16.0;            ///< χ²(3) at about 99.9 %
};

enum class OdometryStatus { kFirstReading, kIntegrated, kRefused };
enum class FixStatus { kApplied, kRefusedCovariance, kRefusedGate };

class Odometry {
 public:
  /// @throws InvalidArgument for a config or start out of range (non-finite, negative).
  explicit Odometry(const OdometryConfig& config = {}, Pose2 start = {},
                    Covariance3 start_covariance = {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4});

  /// Integrates the wheels' motion since the previous reading over dt seconds (dt only
  /// sets v and ω). The first reading only sets the encoder origin.
  OdometryStatus update(const WheelReading& reading, double dt);
  FixStatus apply_fix(const PoseFix& fix);
  /// Puts the walker at `pose` (a new start); the encoder origin is kept.
  void reset(Pose2 pose, const Covariance3& covariance);

  const Pose2& pose() const { return pose_; }  ///< θ continuous (not wrapped)
  const Covariance3& covariance() const { return covariance_; }
  double speed() const { return v_; }         ///< m/s over the last step
  double yaw_rate() const { return omega_; }  ///< rad/s over the last step
  std::uint64_t refused_readings() const { return refused_readings_; }
  std::uint64_t refused_fixes() const { return refused_fixes_; }
  std::uint64_t applied_fixes() const { return applied_fixes_; }

 private:
  OdometryConfig config_;
  Pose2 pose_;
  Covariance3 covariance_;
  std::array<std::int64_t, 2> last_ticks_{};
  bool have_ticks_ = false;
  double v_ = 0.0;
  double omega_ = 0.0;
  std::uint64_t refused_readings_ = 0;
  std::uint64_t refused_fixes_ = 0;
  std::uint64_t applied_fixes_ = 0;
};

}  // namespace harc::walker_arbitration
