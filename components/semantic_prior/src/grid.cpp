#include "harc/semantic_prior/grid.hpp"

#include <harc/base/check.hpp>

namespace harc::semantic_prior {

FloatGrid::FloatGrid(int rows, int cols, float fill) : height(rows), width(cols) {
  HARC_THROW_UNLESS(rows >= 1 && cols >= 1 && rows <= kMaxGridSide && cols <= kMaxGridSide, rows,
                    cols, kMaxGridSide);
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  HARC_THROW_UNLESS(n <= kMaxGridCells, n, kMaxGridCells);
  values.assign(n, fill);
}

double FloatGrid::sum() const {
  double s = 0.0;
  for (float v : values) s += v;
  return s;
}

}  // namespace harc::semantic_prior
