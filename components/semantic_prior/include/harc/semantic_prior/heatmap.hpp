#pragma once
// Prior layers drawn as PNG heatmaps over their map, for people to look at (the .npy files
// are the data). The layer is scaled to [0, the 99th percentile of its positive values] (or
// a given maximum), coloured with
// OpenCV's inferno colour map and blended over the map drawn in class_colours(); cells
// outside the mask show the map alone.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harc/semantic_prior/grid.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

struct HeatmapOptions {
  /// Value drawn at full colour; nullopt = the 99th percentile of the positive values in the mask.
  std::optional<float> max_value;
  /// How much of the colour covers the map, 0..1.
  double opacity = 0.75;
  /// Pixels per cell in the image (1..8).
  int scale = 2;
};

/// @param mask empty (every cell) or one entry per cell, non-zero = has data.
/// @throws InvalidArgument for a layer of another size than the map, a bad mask size or
///         options out of range; IoError when the file cannot be written.
void write_heatmap_png(const std::string& path, const FloatGrid& layer, const SemanticMap& map,
                       const std::vector<std::uint8_t>& mask = {},
                       const HeatmapOptions& options = {});

/// The map alone in class_colours() (a preview PNG), `scale` pixels per cell.
void write_map_preview_png(const std::string& path, const SemanticMap& map, int scale = 2);

}  // namespace harc::semantic_prior
