#pragma once
// Hand-made maps for the world and user tests: free rectangles inside an occupied frame.
#include <vector>

#include "harc/walker_arbitration/occupancy_map.hpp"

namespace harc::walker_can_sim::testing {

using walker_arbitration::CellState;
using walker_arbitration::MapGeometry;
using walker_arbitration::OccupancyMap;

/// A map of width_m × height_m at 5 cm, free inside, occupied on the outermost ring of cells;
/// `blocks` are [x0, y0, x1, y1] rectangles (m) made occupied.
inline OccupancyMap room(double width_m, double height_m,
                         const std::vector<std::vector<double>>& blocks = {}) {
  MapGeometry g;
  g.resolution = 0.05;
  g.width = static_cast<int>(width_m / g.resolution + 0.5);
  g.height = static_cast<int>(height_m / g.resolution + 0.5);
  std::vector<CellState> cells(static_cast<std::size_t>(g.width) * g.height, CellState::kFree);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const double cx = (x + 0.5) * g.resolution, cy = (y + 0.5) * g.resolution;
      bool occupied = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
      for (const auto& b : blocks)
        occupied = occupied || (cx >= b[0] && cx < b[2] && cy >= b[1] && cy < b[3]);
      if (occupied) cells[static_cast<std::size_t>(y) * g.width + x] = CellState::kOccupied;
    }
  }
  return OccupancyMap(g, std::move(cells));
}

}  // namespace harc::walker_can_sim::testing
