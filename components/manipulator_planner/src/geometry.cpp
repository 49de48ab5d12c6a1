#include "harc/manipulator_planner/geometry.hpp"

#include <limits>

namespace harc::manipulator_planner {

Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(xyz);
  t.rotate(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
  return t;
}

Eigen::AlignedBox3d bounding_box(const Capsule& c) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(c.radius);
  return Eigen::AlignedBox3d(c.a.cwiseMin(c.b) - r, c.a.cwiseMax(c.b) + r);
}

namespace {
/// The box of a local box of half extents `half` placed at `pose`: |R|·half about the centre.
Eigen::AlignedBox3d placed(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) {
  const Eigen::Vector3d extent = pose.linear().cwiseAbs() * half;
  return Eigen::AlignedBox3d(pose.translation() - extent, pose.translation() + extent);
}
}  // namespace

Eigen::AlignedBox3d bounding_box(const Box& b) { return placed(b.pose, b.size / 2); }

Eigen::AlignedBox3d bounding_box(const Cylinder& c) {
  return placed(c.pose, Eigen::Vector3d(c.radius, c.radius, c.length / 2));
}

double box_gap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  if (a.isEmpty() || b.isEmpty()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d gap =
      (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

}  // namespace harc::manipulator_planner
