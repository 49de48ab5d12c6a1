#pragma once
// The probabilistic roadmap of a map's free space and the reference paths planned on it
// (thesis §4.4 step 1–2: "a PRM over the a-priori map, about 4 nodes per m²", "the shortest
// roadmap path, interpolated with a G2 clothoid spline"). The offline behavioural map and
// the online controller plan their paths with the same two calls:
//
//   Roadmap roadmap = build_roadmap(map, options);                 // OMPL PRM, seeded
//   ReferencePlan plan = plan_reference(roadmap, map, start, goal);  // shortest + G2
//
// The roadmap is built with ompl::geometric::PRM on R² bounded by the map, a state being valid
// when it lies in a free cell, not dangerous (stairs: a reference path never leads onto them),
// whose clearance (distance to the nearest cell that is not free) is at least `clearance`; edges
// are checked every half cell. Node count = density × free area of the cells that are valid.
// Sampling uses the roadmap's own seeded generator and a linear nearest-neighbour structure, so the
// same map and options give the same roadmap bit for bit in any process, whatever else used OMPL's
// global RNG before.
//
// The roadmap itself is plain values (nodes, edges): no OMPL type leaves this header.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "harc/walker_arbitration/clothoid_spline.hpp"
#include "harc/walker_arbitration/geometry.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"

namespace harc::walker_arbitration {

struct RoadmapOptions {
  double density = 4.0;             ///< nodes per m² of valid free space
  double clearance = 0.4;           ///< m: nodes and edges keep at least this from obstacles
  int neighbours = 10;              ///< PRM's k nearest neighbours tried per new node
  std::uint32_t seed = 1;           ///< sampling seed
  std::size_t max_nodes = 200'000;  ///< bound: a huge map is refused, not sampled for hours
};

struct RoadmapEdge {
  int a = 0, b = 0;  ///< node indices, a < b
  double length = 0.0;
};

struct Roadmap {
  std::vector<Point2> nodes;
  std::vector<RoadmapEdge> edges;
  RoadmapOptions options;     ///< what it was built with (plan_reference's clearance)
  double free_area_m2 = 0.0;  ///< area of the valid cells the density refers to
  std::vector<std::vector<std::pair<int, double>>> adjacency;  ///< node → (neighbour, length)
};

/// The PRM of `map`'s free space.
/// @throws InvalidArgument for options out of range (density, clearance ≤ 0, neighbours < 1),
///         ConfigError when more than max_nodes nodes would be needed.
Roadmap build_roadmap(const OccupancyMap& map, const RoadmapOptions& options = {});

/// The axis-aligned box the map's grid covers in the map frame (the grid may be rotated).
struct MapBox {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};
MapBox map_box(const OccupancyMap& map);

/// True when p is a valid roadmap state: a free cell, not dangerous, clearance ≥ `clearance`.
bool clear_at(const OccupancyMap& map, Point2 p, double clearance);
/// True when every point of the segment a–b, checked every half cell, is clear_at.
bool clear_segment(const OccupancyMap& map, Point2 a, Point2 b, double clearance);

/// The shortest path over the roadmap from `start` to `goal` (A*, Euclidean edge lengths),
/// start and goal joined to the nearest nodes they see (clear_segment, at most `neighbours`
/// tried each). Returns the points start, nodes…, goal; empty when no path joins them.
std::vector<Point2> shortest_path(const Roadmap& roadmap, const OccupancyMap& map, Point2 start,
                                  Point2 goal);

enum class PlanStatus : std::uint8_t {
  kOk,
  kStartNotFree,  ///< the start is outside the map, not free, dangerous or too close to a wall
  kGoalNotFree,
  kNoPath,        ///< no roadmap path joins them (another component, a too-sparse roadmap)
  kCurveBlocked,  ///< the smoothed curve passes closer to an obstacle than curve_clearance
};
const char* to_string(PlanStatus s);

struct PlanOptions {
  /// Start heading to keep (the walker's pose); nullopt leaves it free.
  std::optional<double> start_heading;
  /// The smoothed curve must keep at least this clearance everywhere (checked every 5 cm);
  /// below the roadmap's, because the curve rounds the corners the straight edges cut.
  double curve_clearance = 0.25;
  /// Waypoints re-inserted, at most, where the curve comes too close (then kCurveBlocked).
  int max_refinements = 32;
};

struct ReferencePlan {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Point2> roadmap_path;     ///< shortest_path's points
  std::vector<Point2> waypoints;        ///< the points the spline interpolates
  std::optional<ClothoidSpline> curve;  ///< set when status is kOk
  double min_clearance = 0.0;           ///< along the curve, m (kOk)
};

/// The reference path from `start` to `goal`: shortest_path, shortcut (a waypoint is dropped
/// while the straight line that replaces it stays clear), fit_g2_spline through the rest
/// (start heading as given, end free), then checked against the map; where the curve comes
/// closer than curve_clearance the dropped waypoints of that span are put back, halving it,
/// and the spline refitted. Expected failures are statuses, not exceptions.
/// @throws InvalidArgument for non-finite inputs.
ReferencePlan plan_reference(const Roadmap& roadmap, const OccupancyMap& map, Point2 start,
                             Point2 goal, const PlanOptions& options = {});
/// The same from a pose: its heading is the curve's start heading.
ReferencePlan plan_reference(const Roadmap& roadmap, const OccupancyMap& map, const Pose2& start,
                             Point2 goal, PlanOptions options = {});

}  // namespace harc::walker_arbitration
