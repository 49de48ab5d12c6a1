#pragma once
// Semantic priors over the map (the thesis's future work; /semantic/priors on the DDS side):
// a plain grid of per-cell values, where people tend to stop and where the stairs are.
//
// Effects, both optional (an empty grid changes nothing):
//  * speed: the reference speed used for ω* = v_ref κ* is v_ref = v (1 − stop_slowdown · p),
//    p the cell's stop probability, never below min_speed_factor · v: guidance eases off the
//    turn where people usually stop (a doorway, a coffee machine) instead of pulling on;
//  * stairs: a cell flagged stairs counts as dangerous, as the map's dangerous layer does
//    (guidance never disengages there; detours avoid it through the map).

#include <cstdint>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

struct SemanticPriors {
  Point2 origin;
  double cell_size = 1.0;
  int width = 0, height = 0;
  std::vector<float> stop_probability;  ///< row-major, iy * width + ix, in [0, 1]
  std::vector<std::uint8_t> stairs;     ///< non-zero = stairs; empty or one per cell

  /// The stop probability of the cell holding p (0 outside, or without the layer; values
  /// outside [0, 1] or not finite are read as 0 and 1 by clamping, NaN as 0).
  double stop_probability_at(Point2 p) const;
  bool stairs_at(Point2 p) const;
  /// Sizes consistent, cell_size > 0, origin finite, at most 2^24 cells.
  bool valid() const;
};

struct PriorConfig {
  double stop_slowdown = 0.8;  ///< the slope applied to p
  double min_speed_factor = 0.2;
};

/// v_ref / v for the cell holding p.
double reference_speed_factor(const SemanticPriors& priors, Point2 p, const PriorConfig& config);

}  // namespace harc::walker_arbitration
