#pragma once
// Distances and contacts between the arm's capsules (arm_model.hpp) and the cell's static
// geometry (table and obstacles) or a set of human capsules (human_model.hpp), computed by
// FCL 0.7 (fcl::distance, fcl::collide on fcl::Capsuled / Boxd / Cylinderd; capsule pairs
// have an exact closed form in FCL, shapes against boxes and cylinders go through GJK, good
// to about 1e-6 m). The robot's base capsule is left out of the static checks: it is bolted
// to the mount and cannot move into anything; it counts against the person. The static
// checks include the arm against itself (ArmModel::self_collision_pairs, closed-form
// capsule distances): a folded wrist touching the upper arm is as invalid as the table.
//
// The FCL headers stay in collision.cpp.
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/geometry.hpp"

#include <memory>
#include <string>
#include <vector>

namespace harc::manipulator_planner {

struct Separation {
  /// Smallest surface distance, m; 0 when touching or overlapping; +inf when nothing to
  /// measure against.
  double distance = 0.0;
  std::string robot_part;  ///< the arm's capsule name (ArmModel::capsules())
  std::string other;       ///< "table", an obstacle's name, or "human[i]" (index into the set)
};

class CollisionChecker {
 public:
  /// Builds the static geometry once. Keeps a copy of the arm model.
  explicit CollisionChecker(const Cell& cell);
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;

  /// Arm at q against the table, the obstacles and itself (`other` = "self:<capsule>").
  Separation distance_to_static(const Joints& q) const;
  /// Arm at q against the table and obstacles only.
  Separation distance_to_scene(const Joints& q) const;
  /// Arm at q against `human` (capsules in the world frame).
  Separation distance_to_human(const Joints& q, const std::vector<Capsule>& human) const;
  /// The smaller of the two.
  Separation distance(const Joints& q, const std::vector<Capsule>& human) const;
  /// True when any arm capsule touches the static geometry, another non-adjacent arm capsule
  /// or a human capsule.
  bool in_collision(const Joints& q, const std::vector<Capsule>& human) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace harc::manipulator_planner
