#pragma once
// The obstacle exception (thesis §4.5, "a dynamic obstacle → replan a clothoid around it and
// re-join"): obstacles are circles in the map frame (/walker/obstacles).
//
// Blocked stretch: the first run of the reference, scanned every check_step from s_now over
// `lookahead` metres, passing closer than min_clearance to an obstacle's edge; runs less
// than approach + rejoin apart are merged into one (one detour around a cluster).
// Detour, for the blocked stretch [s_in, s_out]: a G2 clothoid spline (fit_g2_spline) with
// the walker's heading at its start and the reference's at its end through
//   the walker's position,
//   c(s_in − approach) when that lies ahead of the walker by more than `approach`/2,
//   per obstacle of the stretch, in the order of its closest point s_j on the reference,
//     the point centre + side · n(s_j) · (radius + offset) (n the reference's left normal),
//   c(s_out + rejoin), or the reference's end when that is nearer,
// then the rest of the reference from there: the result runs from the walker to the goal.
// A candidate is kept when every point of its new part, every check_step, is min_clearance clear of
// every obstacle's edge and, with a map, in a free cell with clearance ≥ min_map_clearance that is
// not dangerous (nor stairs in the priors). Candidates: both sides (+1 left, −1 right) at offset =
// margin, then at 1.5 and 2 × margin; the shortest valid one at the smallest offset wins. None
// valid, or the goal itself blocked: kBlocked (the caller keeps its reference and counts it).

#include <cstddef>
#include <optional>
#include <vector>

#include "harc/walker_arbitration/clothoid_spline.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"
#include "harc/walker_arbitration/semantic_priors.hpp"

namespace harc::walker_arbitration {

struct Circle {
  Point2 center;
  double radius = 0.0;
};

struct DetourConfig {
  double margin = 0.7;             ///< waypoint offset beyond the radius, m
  double min_clearance = 0.4;      ///< from an obstacle's edge, m (the walker's half width + room)
  double min_map_clearance = 0.3;  ///< from the nearest non-free cell, m
  double lookahead = 6.0;          ///< m of reference checked ahead of the walker
  double approach = 1.5;           ///< m before the blocked stretch where the detour leaves
  double rejoin = 1.5;             ///< m after it where the detour re-joins
  double check_step = 0.05;        ///< m
};

/// At most this many obstacles are considered (a longer list is a caller error).
constexpr std::size_t kMaxObstacles = 64;

enum class DetourStatus { kClear, kDetour, kBlocked };

struct Detour {
  DetourStatus status = DetourStatus::kClear;
  std::optional<ClothoidSpline> path;  ///< kDetour: walker → detour → rest of the reference
  double blocked_from = 0.0, blocked_to = 0.0;  ///< the stretch of the old reference, s
  double rejoin_s = 0.0;  ///< where on the old reference the detour re-joins it
  int side = 0;           ///< +1 passed on the left, −1 on the right
};

/// @throws InvalidArgument for more than kMaxObstacles obstacles or a non-finite or negative
///         circle.
void check_obstacles(const std::vector<Circle>& obstacles);
/// @throws InvalidArgument for a config value out of range.
void check_detour_config(const DetourConfig& config);

/// The first blocked stretch [s_in, s_out] of `reference` ahead of s_now; nullopt when clear.
/// @throws InvalidArgument for more than kMaxObstacles obstacles, a non-finite or negative
///         obstacle, or a config value out of range.
std::optional<std::pair<double, double>> blocked_stretch(const ClothoidSpline& reference,
                                                         double s_now,
                                                         const std::vector<Circle>& obstacles,
                                                         const DetourConfig& config = {});

/// The rule above. `map` may be null (only the obstacles are checked); with `priors`, a
/// cell flagged stairs is dangerous for the detour as the map's layer is.
Detour plan_detour(const ClothoidSpline& reference, const Pose2& pose, double s_now,
                   const std::vector<Circle>& obstacles, const OccupancyMap* map,
                   const DetourConfig& config = {}, const SemanticPriors* priors = nullptr);

/// The part of `curve` from arc length s to its end, its heading shifted by a multiple of
/// 2π to continue from `heading` (the G1 fit reaches a heading up to 2π).
/// @throws InvalidArgument unless 0 ≤ s < length().
std::vector<Clothoid> spline_tail(const ClothoidSpline& curve, double s, double heading);

}  // namespace harc::walker_arbitration
