#include "harc/manipulator_planner/geometry.hpp"

#include <algorithm>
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

double capsule_distance(const Capsule& p, const Capsule& q) {
  const Eigen::Vector3d d1 = p.b - p.a, d2 = q.b - q.a, r = p.a - q.a;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    // both points
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const double gap = ((p.a + s * d1) - (q.a + t * d2)).norm() - p.radius - q.radius;
  return std::max(0.0, gap);
}

double box_gap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  if (a.isEmpty() || b.isEmpty()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d gap =
      (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(Eigen::Vector3d::Zero());
  return gap.norm();
}

}  // namespace harc::manipulator_planner
