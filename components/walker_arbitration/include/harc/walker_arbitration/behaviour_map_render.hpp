#pragma once
// The PNG picture of a behavioural map (OpenCV): the occupancy map (free white, occupied
// black, unknown grey, dangerous cells orange), the roadmap (grey edges, dark nodes), each
// 1 m cell tinted by its majority class (Left blue, Right red, Straight green; stronger with
// more entries) and, per class present in the cell, an arrow along that class's mean heading
// (length ∝ the class's share of the cell's entries).

#include <string>

#include "harc/walker_arbitration/maneuver.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"
#include "harc/walker_arbitration/roadmap.hpp"

namespace harc::walker_arbitration {

struct RenderOptions {
  double pixels_per_metre = 20.0;
  bool draw_roadmap = true;
};

/// Writes the PNG. @throws InvalidArgument for pixels_per_metre outside (0, 200] or an image
///         of more than 2^26 pixels; IoError when OpenCV cannot write `path`.
void render_behaviour_map(const OccupancyMap& map, const Roadmap& roadmap,
                          const BehaviourGrid& grid, const std::string& path,
                          const RenderOptions& options = {});

}  // namespace harc::walker_arbitration
