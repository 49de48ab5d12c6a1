#pragma once
// Geometric value types shared by the cell, robot and human models and the collision checks.
// Frames are right-handed, metres and radians; a pose is an Eigen::Isometry3d mapping a
// child frame's coordinates into its parent's (world ← child).
#include <Eigen/Geometry>

namespace harc::manipulator_planner {

/// All points within `radius` of the segment a–b (a == b is a sphere).
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// A box of full edge lengths `size`, centred on `pose`'s origin, edges along its axes.
struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// A cylinder of `radius` and full `length` along `pose`'s z axis, centred on its origin.
struct Cylinder {
  double radius = 0.0;
  double length = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// Axis-aligned bounding boxes, for cheap lower bounds before an exact (FCL) distance.
Eigen::AlignedBox3d bounding_box(const Capsule& c);
Eigen::AlignedBox3d bounding_box(const Box& b);
Eigen::AlignedBox3d bounding_box(const Cylinder& c);
/// Gap between two boxes, 0 when they overlap: a lower bound of the distance between
/// anything inside one and anything inside the other.
double box_gap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b);

/// Surface distance between two capsules (0 when they touch or overlap): the closest points
/// of their segments (C. Ericson, "Real-Time Collision Detection", 2005, §5.1.9, the same
/// closed form FCL uses for capsule pairs) less both radii. No allocation: the planner's
/// per-slot clearance calls it millions of times (FCL's per-call object set-up dominated).
double capsule_distance(const Capsule& p, const Capsule& q);

/// Pose from a translation and fixed-axis roll-pitch-yaw (URDF convention):
/// R = Rz(yaw) · Ry(pitch) · Rx(roll).
Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace harc::manipulator_planner
