#pragma once
// The training data of the behavioural map (thesis §4.4 step 2): random start/goal pairs on
// the roadmap, their reference paths (plan_reference: shortest roadmap path, G2 clothoids),
// and the labelled sub-trajectory segments cut from them.
//
// Label of a segment (12 samples, 1.1 m): its heading change Δθ = θ_12 − θ_1 (continuous
// along the curve). Left when Δθ > turn_threshold, Right when Δθ < −turn_threshold, Straight
// otherwise. The default 0.2 rad (11.5°) over 1.1 m is a mean curvature of 0.18 1/m, a
// 5.5 m radius: a walker that turns less than that is following a corridor, not turning.
//
// Balance (the thesis's "1800 paths, balanced over classes"): a path's class is the label of
// its segment of largest |Δθ| (so Straight only when no segment turns), and pairs are drawn
// until each class has its quota of paths (paths/3, the remainder to Left, Right): a class
// whose quota is full rejects further paths. Segments of the accepted paths are then balanced
// by keeping, per class, as many as the rarest class has (a seeded random subset).

#include <array>
#include <cstdint>
#include <vector>

#include "harc/walker_arbitration/maneuver.hpp"
#include "harc/walker_arbitration/roadmap.hpp"

namespace harc::walker_arbitration {

constexpr double kDefaultTurnThreshold = 0.2;  ///< rad of heading change over a segment

/// The label of `segment` from its heading change. @throws InvalidArgument unless
/// threshold > 0.
Maneuver label_segment(const Segment& segment, double turn_threshold = kDefaultTurnThreshold);

struct PathSetOptions {
  int paths = 1800;
  std::uint32_t seed = 1;
  double min_distance = 3.0;     ///< m between start and goal
  double segment_stride = 0.25;  ///< m between the starts of consecutive segments
  double turn_threshold = kDefaultTurnThreshold;
  int attempts_per_path = 50;  ///< bound: at most paths × this pairs are drawn
};

struct GeneratedPath {
  ClothoidSpline curve;
  std::vector<Point2> waypoints;
  Maneuver path_class = Maneuver::kStraight;
};

struct PathSet {
  std::vector<GeneratedPath> paths;
  std::array<int, kManeuverCount> paths_per_class{};
  int attempts = 0;       ///< start/goal pairs drawn
  int plan_failures = 0;  ///< pairs plan_reference did not return kOk for
};

/// Draws start/goal pairs among the roadmap's nodes (uniformly, at least min_distance apart)
/// until every class has its quota or the attempts are spent (then fewer paths: the caller
/// reports it).
/// @throws InvalidArgument for bad options or a roadmap with fewer than 2 nodes.
PathSet generate_paths(const Roadmap& roadmap, const OccupancyMap& map,
                       const PathSetOptions& options = {});

struct LabelledSegment {
  SegmentFeatures features{};
  Maneuver label = Maneuver::kStraight;
  double heading_change = 0.0;  ///< Δθ, rad
  /// The path it was cut from (−1: none). Segments of one path overlap, so the trainer keeps
  /// a path's segments on one side of the train/validation split.
  int path = -1;
};

/// Segments of `curve` starting every `stride` m from s = 0, labelled.
std::vector<LabelledSegment> curve_segments(const ClothoidSpline& curve, double stride,
                                            double turn_threshold = kDefaultTurnThreshold);

/// Every class cut to the size of the rarest (a seeded random subset, order shuffled).
std::vector<LabelledSegment> balance_segments(std::vector<LabelledSegment> segments,
                                              std::uint32_t seed);

}  // namespace harc::walker_arbitration
