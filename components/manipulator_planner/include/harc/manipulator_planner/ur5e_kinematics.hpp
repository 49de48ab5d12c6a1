#pragma once
// UR5e kinematics from UR's standard Denavit–Hartenberg parameters (ur-protocols.md, UR's
// "DH parameters for calculations of kinematics and dynamics"):
//
//   ^{i-1}T_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i),   ^0T_6 = ^0T_1 ··· ^5T_6
//   d = (0.1625, 0, 0, 0.1333, 0.0997, 0.0996), a = (0, −0.425, −0.3922, 0, 0, 0),
//   α = (π/2, 0, 0, π/2, −π/2, 0)
//
// Frame 0 is the robot's base frame (the controller's "base", z along joint 1), frame 6 the
// tool flange (the controller's TCP with a zero TCP offset). The same table drives ur_sim's
// arm (tools/sim/ur); the tests check that both give the same flange pose.
//
// Inverse kinematics is the closed form of K. P. Hawkins, "Analytic Inverse Kinematics for
// the Universal Robots UR-5/UR-10 Arms" (Georgia Tech, 2013), §2: θ1 from the wrist centre
// p05 = ^0T_6 · (0, 0, −d6) (2 branches, "shoulder left/right"), θ5 from the flange position
// (2 branches, "wrist up/down"), θ6 from the flange axes, θ3 by the law of cosines in the
// plane of joints 2–4 (2 branches, "elbow up/down"), θ2 and θ4 from the remaining planar
// chain: up to 8 solutions. The wrist singularity gives finite solutions with the free angle
// taken from a seed and is flagged; poses out of reach give no solution (never NaN).
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace harc::manipulator_planner {

using Joints = std::array<double, 6>;

struct Ur5eDh {
  static constexpr std::array<double, 6> kD{0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  static constexpr std::array<double, 6> kA{0, -0.425, -0.3922, 0, 0, 0};
  static constexpr double kHalfPi = 1.5707963267948966;
  static constexpr std::array<double, 6> kAlpha{kHalfPi, 0, 0, kHalfPi, -kHalfPi, 0};
};

/// ^{i-1}T_i for joint i (0-based index 0..5) at angle θ.
Eigen::Isometry3d dh_transform(int joint, double theta);

/// ^0T_i for i = 0..6 (index 0 is the identity, 6 the flange).
std::array<Eigen::Isometry3d, 7> link_frames(const Joints& q);

/// ^0T_6: the flange in the base frame.
Eigen::Isometry3d forward_kinematics(const Joints& q);

enum class IkStatus {
  kOk,             ///< up to 8 regular solutions (fewer near the workspace's edge)
  kWristSingular,  ///< sin θ5 ≈ 0: joints 4 and 6 are aligned; θ6 is taken from the seed
  kUnreachable,    ///< no solution: out of reach or inside the shoulder offset cylinder
};
const char* to_string(IkStatus s);

struct IkResult {
  IkStatus status = IkStatus::kUnreachable;
  /// Each solution with every angle wrapped to (−π, π]; FK of each equals the target.
  std::vector<Joints> solutions;
};

/// Every IK solution for a flange pose in the base frame. `seed` fixes the free angle θ6 at
/// the wrist singularity (|sin θ5| ≤ `singular_tolerance`). The UR's d4 offset keeps the wrist
/// centre off joint 1's axis, so θ1 is always determined; at the branch boundaries (wrist
/// centre at distance d4 from the axis, arm stretched) two solutions coincide.
/// @throws InvalidArgument when the pose is not finite or its rotation is not orthonormal
IkResult inverse_kinematics(const Eigen::Isometry3d& flange_in_base, const Joints& seed = {},
                            double singular_tolerance = 1e-9);

}  // namespace harc::manipulator_planner
