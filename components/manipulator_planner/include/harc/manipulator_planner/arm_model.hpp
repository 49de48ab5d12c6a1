#pragma once
// The UR5e as the planner sees it: where it is mounted, its joint limits, the tool, and a
// capsule model of every link placed by the DH frames (ur5e_kinematics.hpp).
//
// Capsule sizes: the published UR5e capsule approximation in ur-protocols.md ("UR5e
// figures": shoulder 0.06/0.06, upper-arm joint 0.06/0.06 and link 0.05/0.20, forearm joint
// 0.055/0.06 and link 0.038/0.19, wrist1 0.04/0.07, wrist2 0.04/0.06 and 0.04/0.04, wrist3
// cylinder 0.04/0.02; radius/half-length). Each link gets one capsule with the largest
// radius of its parts, so the model covers the published one. The DH table collapses the
// links' offsets along the joint axes (d2 = d3 = 0, d4 = 0.1333 is their sum); the upper arm
// and forearm tubes are placed at UR's physical offsets along the shoulder axis, 0.138 m and
// 0.138 − 0.131 = 0.007 m (shoulder_offset, elbow_offset of ROS-Industrial's UR5e
// description, as recalled and used by public UR5e models; not measured), and the joint
// housings span the gaps, so no capsule sits on a DH line that the real arm leaves.
#include "harc/manipulator_planner/geometry.hpp"
#include "harc/manipulator_planner/ur5e_kinematics.hpp"

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace harc::manipulator_planner {

struct JointLimits {
  Joints min_position{}, max_position{};  ///< rad
  Joints max_speed{};                     ///< rad/s, > 0
  Joints max_acceleration{};              ///< rad/s², > 0
  /// True when every joint of q lies within [min_position, max_position].
  bool contains(const Joints& q) const;
};

/// A capsule fixed to DH frame `frame` (0 = base, 1..6 after joint 1..6), in that frame.
struct LinkCapsule {
  std::string name;
  int frame = 0;
  Capsule local;
};

/// The link capsules described above (names: base, shoulder, upper_arm, elbow, forearm,
/// wrist1, wrist2, wrist3), without the tool.
std::vector<LinkCapsule> ur5e_link_capsules();

/// The tool on the flange: TCP = flange · Tz(length); its capsule runs from the flange to
/// the TCP.
struct Tool {
  double length = 0.0;  ///< m, along the flange's z
  double radius = 0.0;  ///< m; 0 = no tool capsule
};

class ArmModel {
 public:
  /// @param base_in_world the mounting pose (world ← robot base frame 0)
  /// @throws InvalidArgument for non-finite values, min > max, speeds or accelerations ≤ 0,
  ///         a negative tool length or radius
  ArmModel(const Eigen::Isometry3d& base_in_world, JointLimits limits, Tool tool);

  const Eigen::Isometry3d& base_in_world() const { return base_in_world_; }
  const JointLimits& limits() const { return limits_; }
  const Tool& tool() const { return tool_; }
  /// Link capsules plus, when the tool has a radius, "tool".
  const std::vector<LinkCapsule>& capsules() const { return capsules_; }

  /// TCP in the world frame.
  Eigen::Isometry3d tcp_in_world(const Joints& q) const;
  /// Every capsule of capsules(), placed in the world frame for configuration q.
  std::vector<Capsule> world_capsules(const Joints& q) const;

  /// Pairs (i, k), i < k, of capsules() checked against each other for self-collision: those
  /// at least kSelfCollisionGap apart in the chain order base … wrist3, tool. Closer ones
  /// share a joint housing (shoulder–upper arm, upper arm–elbow–forearm, …) and touch by
  /// construction; the UR5e's physical offsets keep the upper arm and forearm tubes apart
  /// (0.131 m along the elbow axis), so the folds that do collide are the wrist and tool
  /// against the upper arm, shoulder and base, and the forearm against the base.
  const std::vector<std::pair<std::size_t, std::size_t>>& self_collision_pairs() const {
    return self_pairs_;
  }
  static constexpr std::size_t kSelfCollisionGap = 3;
  /// Smallest surface distance between the self_collision_pairs() of `world`
  /// (world_capsules(q)); 0 when two of them touch; +inf without pairs. `which`, when
  /// given, receives the closest pair.
  double self_distance(const std::vector<Capsule>& world,
                       std::pair<std::size_t, std::size_t>* which = nullptr) const;

  /// Every IK solution for a TCP pose in the world that lies within the joint limits; each
  /// joint takes, among its values θ + 2πk inside the limits, the one closest to `seed`.
  /// Sorted by distance to `seed` (Euclidean in joint space), closest first.
  struct Solutions {
    IkStatus status = IkStatus::kUnreachable;  ///< of the unlimited IK
    std::vector<Joints> within_limits;
  };
  Solutions inverse_kinematics(const Eigen::Isometry3d& tcp_in_world, const Joints& seed) const;
  /// The solution closest to `seed`, or nullopt when none is within the limits.
  std::optional<Joints> closest_solution(const Eigen::Isometry3d& tcp_in_world,
                                         const Joints& seed) const;

 private:
  Eigen::Isometry3d base_in_world_;
  JointLimits limits_;
  Tool tool_;
  std::vector<LinkCapsule> capsules_;
  std::vector<std::pair<std::size_t, std::size_t>> self_pairs_;
};

}  // namespace harc::manipulator_planner
