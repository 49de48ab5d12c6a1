#pragma once
// Hand-made maps for the offline behavioural-map tests, built from values (no files).

#include <cstdint>
#include <vector>

#include "harc/walker_arbitration/occupancy_map.hpp"

namespace harc::walker_arbitration::test {

/// A `width_m` × `height_m` room at 5 cm, walls one cell thick all round, plus the
/// axis-aligned occupied boxes [x0, x1) × [y0, y1) (metres from the lower-left corner).
struct Box {
  double x0, y0, x1, y1;
};
/// `dangerous` boxes mark cells of the dangerous layer (none: no layer).
inline OccupancyMap room(double width_m, double height_m, const std::vector<Box>& boxes = {},
                         const std::vector<Box>& dangerous = {}) {
  MapGeometry g;
  g.resolution = 0.05;
  g.width = static_cast<int>(width_m / g.resolution + 0.5);
  g.height = static_cast<int>(height_m / g.resolution + 0.5);
  std::vector<CellState> cells(static_cast<std::size_t>(g.width * g.height), CellState::kFree);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const double cx = (x + 0.5) * g.resolution, cy = (y + 0.5) * g.resolution;
      bool occupied = x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1;
      for (const Box& b : boxes)
        occupied = occupied || (cx >= b.x0 && cx < b.x1 && cy >= b.y0 && cy < b.y1);
      if (occupied) cells[static_cast<std::size_t>(y * g.width + x)] = CellState::kOccupied;
    }
  std::vector<std::uint8_t> layer;
  if (!dangerous.empty()) {
    layer.assign(cells.size(), 0);
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const double cx = (x + 0.5) * g.resolution, cy = (y + 0.5) * g.resolution;
        for (const Box& b : dangerous)
          if (cx >= b.x0 && cx < b.x1 && cy >= b.y0 && cy < b.y1)
            layer[static_cast<std::size_t>(y * g.width + x)] = 1;
      }
  }
  return OccupancyMap(g, std::move(cells), std::move(layer));
}

}  // namespace harc::walker_arbitration::test
