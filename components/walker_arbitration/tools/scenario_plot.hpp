#pragma once
// walker_scenario's PNG (thesis Figures 4.8–4.9): above, the map with the walked path coloured
// by the drives' torque (blue none → red at the clamp) and the goal; below, τ_r, τ_l and the
// arbitration's λ over time.
#include <string>
#include <vector>

#include "harc/walker_arbitration/occupancy_map.hpp"
#include "harc/walker_arbitration/scenario_metrics.hpp"

namespace harc::walker_arbitration {

/// @throws IoError when the file cannot be written.
void write_scenario_png(const OccupancyMap& map, const std::vector<ScenarioSample>& samples,
                        Point2 goal, const std::string& path);

}  // namespace harc::walker_arbitration
