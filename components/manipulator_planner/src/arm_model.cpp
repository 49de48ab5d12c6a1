#include "harc/manipulator_planner/arm_model.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace harc::manipulator_planner {
namespace {

constexpr double kTwoPi = 6.283185307179586;
// Physical offsets of the upper arm and forearm tubes along the shoulder axis (see header).
constexpr double kShoulderOffset = 0.138;
constexpr double kElbowOffset = 0.131;

Capsule along(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  return Capsule{a, b, radius};
}

bool finite(const Joints& j) {
  return std::all_of(j.begin(), j.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

bool JointLimits::contains(const Joints& q) const {
  for (std::size_t j = 0; j < 6; ++j)
    if (!(q[j] >= min_position[j] && q[j] <= max_position[j])) return false;
  return true;
}

std::vector<LinkCapsule> ur5e_link_capsules() {
  const auto& d = Ur5eDh::kD;
  const auto& a = Ur5eDh::kA;
  using V = Eigen::Vector3d;
  const double forearm_z = kShoulderOffset - kElbowOffset;
  return {
      // Base column from the mounting flange up to the shoulder axis (frame 0, z = joint 1).
      {"base", 0, along(V(0, 0, 0), V(0, 0, d[0]), 0.06)},
      // Shoulder housing along the shoulder axis z1, from joint 1's axis to the upper arm.
      {"shoulder", 1, along(V(0, 0, 0), V(0, 0, kShoulderOffset), 0.06)},
      // Upper arm in frame 2: from the shoulder (x2 = −a2) to the elbow (origin 2).
      {"upper_arm", 2, along(V(-a[1], 0, kShoulderOffset), V(0, 0, kShoulderOffset), 0.06)},
      // Elbow housing along z2, from the upper arm tube to the forearm tube.
      {"elbow", 2, along(V(0, 0, kShoulderOffset), V(0, 0, forearm_z), 0.055)},
      // Forearm in frame 3: from the elbow (x3 = −a3) to wrist 1 (origin 3).
      {"forearm", 3, along(V(-a[2], 0, forearm_z), V(0, 0, forearm_z), 0.055)},
      // Wrist 1 housing along z3 up to wrist 1's centre at d4.
      {"wrist1", 3, along(V(0, 0, forearm_z), V(0, 0, d[3]), 0.04)},
      // Wrist 2 along z4 (origin 4 is wrist 1's centre) up to wrist 2's axis at d5.
      {"wrist2", 4, along(V(0, 0, 0), V(0, 0, d[4]), 0.04)},
      // Wrist 3 along z5 up to the flange at d6.
      {"wrist3", 5, along(V(0, 0, 0), V(0, 0, d[5]), 0.04)},
  };
}

ArmModel::ArmModel(const Eigen::Isometry3d& base_in_world, JointLimits limits, Tool tool)
    : base_in_world_(base_in_world), limits_(limits), tool_(tool) {
  HARC_THROW_UNLESS(base_in_world.matrix().allFinite(), "mounting pose must be finite");
  for (std::size_t j = 0; j < 6; ++j) {
    HARC_THROW_UNLESS(std::isfinite(limits.min_position[j]) &&
                          std::isfinite(limits.max_position[j]) &&
                          limits.min_position[j] <= limits.max_position[j],
                      j, limits.min_position[j], limits.max_position[j]);
    HARC_THROW_UNLESS(std::isfinite(limits.max_speed[j]) && limits.max_speed[j] > 0, j,
                      limits.max_speed[j]);
    HARC_THROW_UNLESS(std::isfinite(limits.max_acceleration[j]) && limits.max_acceleration[j] > 0,
                      j, limits.max_acceleration[j]);
  }
  HARC_THROW_UNLESS(std::isfinite(tool.length) && tool.length >= 0, tool.length);
  HARC_THROW_UNLESS(std::isfinite(tool.radius) && tool.radius >= 0, tool.radius);
  capsules_ = ur5e_link_capsules();
  if (tool.radius > 0)
    capsules_.push_back(
        {"tool", 6,
         Capsule{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, tool.length), tool.radius}});
  for (std::size_t i = 0; i < capsules_.size(); ++i)
    for (std::size_t k = i + kSelfCollisionGap; k < capsules_.size(); ++k)
      self_pairs_.emplace_back(i, k);
}

double ArmModel::self_distance(const std::vector<Capsule>& world,
                               std::pair<std::size_t, std::size_t>* which) const {
  HARC_THROW_UNLESS(world.size() == capsules_.size(), world.size(), capsules_.size());
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [i, k] : self_pairs_) {
    const double d = capsule_distance(world[i], world[k]);
    if (d < best) {
      best = d;
      if (which != nullptr) *which = {i, k};
    }
  }
  return best;
}

Eigen::Isometry3d ArmModel::tcp_in_world(const Joints& q) const {
  return base_in_world_ * forward_kinematics(q) * Eigen::Translation3d(0, 0, tool_.length);
}

std::vector<Capsule> ArmModel::world_capsules(const Joints& q) const {
  HARC_THROW_UNLESS(finite(q), "configuration must be finite");
  const auto frames = link_frames(q);
  std::vector<Capsule> out;
  out.reserve(capsules_.size());
  for (const auto& c : capsules_) {
    const Eigen::Isometry3d t = base_in_world_ * frames[static_cast<std::size_t>(c.frame)];
    out.push_back(Capsule{t * c.local.a, t * c.local.b, c.local.radius});
  }
  return out;
}

ArmModel::Solutions ArmModel::inverse_kinematics(const Eigen::Isometry3d& tcp_in_world,
                                                 const Joints& seed) const {
  HARC_THROW_UNLESS(finite(seed), "seed must be finite");
  const Eigen::Isometry3d flange =
      base_in_world_.inverse() * tcp_in_world * Eigen::Translation3d(0, 0, -tool_.length);
  const IkResult ik = manipulator_planner::inverse_kinematics(flange, seed);
  Solutions out;
  out.status = ik.status;
  for (const Joints& raw : ik.solutions) {
    Joints q{};
    bool ok = true;
    for (std::size_t j = 0; j < 6 && ok; ++j) {
      // The equivalent θ + 2πk nearest the seed, then the nearest one inside the limits.
      double v = raw[j] + kTwoPi * std::round((seed[j] - raw[j]) / kTwoPi);
      while (v > limits_.max_position[j] && v - kTwoPi >= limits_.min_position[j]) v -= kTwoPi;
      while (v < limits_.min_position[j] && v + kTwoPi <= limits_.max_position[j]) v += kTwoPi;
      ok = v >= limits_.min_position[j] && v <= limits_.max_position[j];
      q[j] = v;
    }
    if (ok) out.within_limits.push_back(q);
  }
  auto dist2 = [&](const Joints& q) {
    double s = 0;
    for (std::size_t j = 0; j < 6; ++j) s += (q[j] - seed[j]) * (q[j] - seed[j]);
    return s;
  };
  std::stable_sort(out.within_limits.begin(), out.within_limits.end(),
                   [&](const Joints& x, const Joints& y) { return dist2(x) < dist2(y); });
  return out;
}

std::optional<Joints> ArmModel::closest_solution(const Eigen::Isometry3d& tcp_in_world,
                                                 const Joints& seed) const {
  Solutions s = inverse_kinematics(tcp_in_world, seed);
  if (s.within_limits.empty()) return std::nullopt;
  return s.within_limits.front();
}

}  // namespace harc::manipulator_planner
