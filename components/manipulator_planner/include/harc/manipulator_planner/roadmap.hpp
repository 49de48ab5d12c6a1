#pragma once
// The static roadmap: an OMPL PRM (or PRM*) over the arm's 6-D joint space, built once per
// cell against the table and obstacles only, and exported as plain values. The person is not
// in it: the time-aware search (sipp_planner.hpp) checks the person on top.
//
// - Validity: within the joint limits and CollisionChecker::distance_to_static ≥
//   static_margin_m (FCL for the table and obstacles, closed form for the arm itself).
// - Motion validation: conservative advancement along the straight joint line (motion_bound.hpp):
//   from a configuration with static clearance d the next check is δ = d − margin further in
//   the weighted joint distance Σ R_m |Δq_m|, so no contact can be skipped whatever the
//   capsules' sizes; a clearance below margin + min_progress_m rejects the edge. (A fixed
//   resolution would need the smallest capsule radius, 0.04 m, as its step in that metric:
//   many more checks where the arm is far from everything.)
// - Sampling: uniform in the box spanned by home and the cell's robot locations, widened by
//   sampling_margin_rad and clipped to the limits (the UR's ±2π joints would otherwise spread
//   the nodes over configurations the cell never uses); seeded (own sampler: OMPL's global
//   seed can be set once per process only); OMPL's linear nearest-neighbour structure (GNAT's
//   pivots are drawn from OMPL's global RNG). The first samples are home and every robot
//   location, so they are nodes 0..M-1 and named.
// - Self-collision: the non-adjacent link capsules (ArmModel::self_collision_pairs) keep the
//   same margin from each other; along an edge both capsules of a pair may move, so their
//   gap is spent at twice the displacement bound.
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/collision.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace harc::manipulator_planner {

struct RoadmapOptions {
  std::size_t nodes = 400;   ///< milestones, named configurations included
  unsigned neighbours = 10;  ///< PRM's k (PRM* chooses its own)
  bool prm_star = false;
  std::uint64_t seed = 1;
  double sampling_margin_rad = 0.8;
  double static_margin_m = 0.01;  ///< clearance to the table and obstacles, m
  double min_progress_m = 0.002;
};
/// @throws InvalidArgument for fewer than 2 or more than 100000 nodes, k = 0 or > 100, a
///         negative or non-finite margin
void validate(const RoadmapOptions& options);

struct Roadmap {
  std::vector<Joints> nodes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  ///< undirected, a < b
  /// "home" and each robot location's name, with its node.
  std::vector<std::pair<std::string, std::uint32_t>> named;

  /// The node of a named configuration. @throws InvalidArgument for an unknown name
  std::uint32_t node(const std::string& name) const;
  /// neighbours()[n]: the nodes sharing an edge with n.
  std::vector<std::vector<std::uint32_t>> adjacency() const;
};

/// The arm against the table and obstacles for the roadmap's checks: an axis-aligned box
/// pre-filter in front of CollisionChecker::distance_to_static (FCL), and the conservative
/// advancement along straight joint-space edges described above.
class StaticClearance {
 public:
  explicit StaticClearance(const Cell& cell);
  /// Lower bounds at q of the distance to the table and obstacles (`scene`: the smallest
  /// box gap between the arm's capsules, base excluded, and the static shapes when it
  /// exceeds `exact_below`, FCL's distance otherwise) and of the arm to itself (`self`,
  /// exact).
  struct Bounds {
    double scene = 0.0, self = 0.0;
  };
  Bounds bounds(const Joints& q, double exact_below) const;
  /// min(scene, self) of bounds(): a lower bound of distance_to_static(q).
  double lower_bound(const Joints& q, double exact_below) const;
  /// Finite, within limits and ≥ margin from the table and obstacles.
  bool valid(const Joints& q, double margin) const;
  /// The straight joint-space motion a → b keeps ≥ margin from the table and obstacles.
  bool motion_valid(const Joints& a, const Joints& b, double margin, double min_progress_m) const;
  const CollisionChecker& checker() const { return checker_; }
  const Joints& lever() const { return lever_; }

 private:
  ArmModel arm_;
  CollisionChecker checker_;
  std::vector<Eigen::AlignedBox3d> static_boxes_;
  std::vector<bool> is_base_;
  Joints lever_{};
};

/// Builds the roadmap (deterministic for a given cell and options). Grows up to 4 × nodes
/// until home and every location are connected.
/// @throws ConfigError when home or a location is in static collision, or the named
///         configurations stay disconnected
Roadmap build_roadmap(const Cell& cell, const RoadmapOptions& options);

}  // namespace harc::manipulator_planner
