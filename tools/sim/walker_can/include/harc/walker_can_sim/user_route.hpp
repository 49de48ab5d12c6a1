#pragma once
// The simulated user's own route to a goal (docs/walker_sim.md, "The user's route"): a grid
// planner with a person's clearance preference, smoothed as a person walks and shifted by a
// lane offset of their own. Deliberately unlike the arbitration's reference (no PRM, no
// clothoids, no behavioural map), so that a compliant user walks a normal route that differs
// from it.
//
// 1. A* over the occupancy grid, 8-connected (no corner cutting past a blocked cell), on
//    cells whose clearance c ≥ c_hard and that are not dangerous; a move of length ℓ costs
//    ℓ (1 + w · max(0, c_pref − c) / (c_pref − c_hard)) (Eq. U1): a person keeps to the
//    middle of a corridor and passes a door where they must. Heuristic: the Euclidean
//    distance (admissible, the cost factor is ≥ 1).
// 2. The cell centres, resampled every `spacing_m`, smoothed by a moving average over
//    `smoothing_m` of arc length (Eq. U2): a long window cuts corners.
// 3. A lateral lane offset o(s) = o₀ + u(s), u an Ornstein–Uhlenbeck process over arc length
//    (correlation length ℓ_u, stationary deviation σ_u), along the smoothed route's left
//    normal, faded in and out over `fade_m` at the ends and limited where the route passes
//    close to walls to what keeps c ≥ c_hard (Eq. U3); smoothed once more.
// Every smoothed or shifted point keeps c ≥ c_hard both at itself (the rear axle) and
// front_reach_m ahead along the route (the walker's front), or stays where it was.
// Expected outcomes are statuses (RouteStatus), not exceptions.
#include <cstdint>
#include <random>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"

namespace harc::walker_can_sim {

struct GridPlannerParams {
  double hard_clearance_m = 0.45;      ///< c_hard: the walker's half width and a margin
  double preferred_clearance_m = 1.0;  ///< c_pref: beyond this, no cost for walls
  double wall_aversion = 4.0;          ///< w of Eq. U1
};

struct RouteShapeParams {
  double spacing_m = 0.1;
  double smoothing_m = 0.8;    ///< moving-average window of Eq. U2
  double offset_min_m = 0.08;  ///< |o₀| drawn uniformly from [offset_min_m, offset_max_m]
  double offset_max_m = 0.25;
  double drift_sigma_m = 0.05;  ///< σ_u of Eq. U3
  double drift_length_m = 3.0;  ///< ℓ_u of Eq. U3
  double fade_m = 1.0;
  /// The walker's front (its front footprint circle) ahead of the rear axle: shifted and
  /// smoothed points keep c_hard there too, along the route's direction.
  double front_reach_m = 0.55;
};

enum class RouteStatus : std::uint8_t { kFound, kStartBlocked, kGoalBlocked, kNoPath };
const char* to_string(RouteStatus status);

struct GridRoute {
  RouteStatus status = RouteStatus::kNoPath;
  std::vector<walker_arbitration::CellIndex> cells;  ///< start cell to goal cell
  double cost = 0.0;                                 ///< Eq. U1 summed, m
};

/// A* of Eq. U1 from the cell of `start` to the cell of `goal`. The start and goal cells
/// must be free (kStartBlocked, kGoalBlocked), the goal not dangerous; their own clearance
/// may be below c_hard (a walker parked by a wall).
GridRoute plan_grid_route(const walker_arbitration::OccupancyMap& map,
                          walker_arbitration::Point2 start, walker_arbitration::Point2 goal,
                          const GridPlannerParams& params);

struct ShapedRoute {
  std::vector<walker_arbitration::Point2> points;       ///< what the person walks through
  std::vector<walker_arbitration::Point2> centre_line;  ///< step 2 alone, before the offset
};

/// Steps 2–3: the points a person walks through, from `start` to `goal`, with the lane
/// offset drawn from `rng`. @pre route.status == kFound.
ShapedRoute shape_route(const walker_arbitration::OccupancyMap& map, const GridRoute& route,
                        walker_arbitration::Point2 start, walker_arbitration::Point2 goal,
                        const GridPlannerParams& planner, const RouteShapeParams& shape,
                        std::mt19937_64& rng);

}  // namespace harc::walker_can_sim
