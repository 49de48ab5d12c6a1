#pragma once
// A prior layer: H × W float32 values, row-major with row 0 the top row of the map image
// (the layout of a map PNG and of a NumPy array of shape (H, W)).

#include <cstddef>
#include <vector>

namespace harc::semantic_prior {

/// Every grid and map is bounded: at most kMaxGridSide a side and kMaxGridCells cells
/// (a 4096² map at 0.4 m is a 1.6 km square).
constexpr int kMaxGridSide = 8192;
constexpr std::size_t kMaxGridCells = std::size_t{1} << 24;

struct FloatGrid {
  int height = 0;
  int width = 0;
  std::vector<float> values;  ///< height · width, index row · width + col

  FloatGrid() = default;
  /// @throws InvalidArgument for a side < 1 or over the bounds above.
  FloatGrid(int rows, int cols, float fill = 0.0F);

  std::size_t size() const { return values.size(); }
  float& at(int row, int col) { return values[static_cast<std::size_t>(row) * width + col]; }
  float at(int row, int col) const { return values[static_cast<std::size_t>(row) * width + col]; }
  /// Σ values (in double).
  double sum() const;
};

}  // namespace harc::semantic_prior
