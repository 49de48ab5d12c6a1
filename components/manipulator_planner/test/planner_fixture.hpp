#pragma once
// Shared by the planner and control-loop tests: the thesis cell, a small seeded roadmap of it
// (built once per test process, only if asked for), hand-made occupancies and a reaching person.
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/human_model.hpp"
#include "harc/manipulator_planner/roadmap.hpp"

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mp = harc::manipulator_planner;

inline const mp::Cell& cell() {
  static const mp::Cell c = mp::load_cell(HARC_CELL_DIR "/thesis_cell.yaml");
  return c;
}

inline mp::RoadmapOptions small_roadmap_options() {
  mp::RoadmapOptions o;
  o.nodes = 60;
  o.seed = 7;
  return o;
}

inline const mp::Roadmap& small_roadmap() {
  static const mp::Roadmap r = mp::build_roadmap(cell(), small_roadmap_options());
  return r;
}

inline const mp::Joints& location(const std::string& name) {
  for (const mp::Location& l : cell().robot_locations)
    if (l.name == name) return l.joints;
  throw std::runtime_error("no location " + name);
}

inline mp::Capsule sphere(const Eigen::Vector3d& c, double r) { return {c, c, r}; }

/// One hypothesis (probability 1) of `n` intervals of `dt`, the capsules of interval k given
/// by `at(k)`.
inline mp::HumanOccupancy occupancy(int n, double dt,
                                    const std::function<std::vector<mp::Capsule>(int)>& at) {
  mp::HumanOccupancy occ;
  occ.stamp = harc::Time(0);
  occ.present = at(0);
  mp::HypothesisOccupancy h;
  h.probability = 1.0;
  for (int k = 0; k < n; ++k) h.intervals.push_back({k * dt, (k + 1) * dt, at(k)});
  occ.hypotheses.push_back(h);
  return occ;
}

inline Eigen::Vector3d tcp(const mp::Joints& q) { return cell().arm.tcp_in_world(q).translation(); }
inline const Eigen::Vector3d kFar(10.0, 10.0, 10.0);

/// A person standing still with the right hand at `hand` and every other joint 0.6 m behind
/// it, at 1.2 m height (a reaching arm), all joints tracked.
inline mp::ObservedSkeleton person_with_hand_at(const Eigen::Vector3d& hand) {
  mp::ObservedSkeleton s;
  for (int j = 0; j < harc::skeleton::kJoints; ++j) {
    s.position.row(j) = Eigen::Vector3d(hand.x(), hand.y() - 0.6, 1.2).transpose();
    s.tracking[static_cast<std::size_t>(j)] = harc::skeleton::Tracking::kTracked;
  }
  for (int j : {harc::skeleton::kHandR, harc::skeleton::kHandTipR, harc::skeleton::kWristR,
                harc::skeleton::kThumbR})
    s.position.row(j) = hand.transpose();
  s.position.row(harc::skeleton::kElbowR) = (hand + Eigen::Vector3d(0, -0.3, 0)).transpose();
  return s;
}
