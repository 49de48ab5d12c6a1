#include "grid_planner.hpp"

#include <cmath>
#include <queue>
#include <utility>

namespace harc::semantic_prior::detail {

RouteField::RouteField(const std::vector<float>& cost, int height, int width, double resolution,
                       int goal_row, int goal_col)
    : width_(width) {
  const std::size_t n = static_cast<std::size_t>(height) * width;
  distance_.assign(n, kClosed);
  next_.assign(n, -1);
  const int goal = goal_row * width + goal_col;
  if (!std::isfinite(cost[static_cast<std::size_t>(goal)])) return;
  using Item = std::pair<float, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  distance_[static_cast<std::size_t>(goal)] = 0.0F;
  next_[static_cast<std::size_t>(goal)] = goal;
  open.push({0.0F, goal});
  static const int kDr[8] = {-1, 1, 0, 0, -1, -1, 1, 1};
  static const int kDc[8] = {0, 0, -1, 1, -1, 1, -1, 1};
  const float straight = static_cast<float>(resolution);
  const float diagonal = static_cast<float>(resolution * std::sqrt(2.0));
  while (!open.empty()) {
    const auto [d, cell] = open.top();
    open.pop();
    if (d > distance_[static_cast<std::size_t>(cell)]) continue;
    const int r = cell / width;
    const int c = cell % width;
    const float here = cost[static_cast<std::size_t>(cell)];
    for (int k = 0; k < 8; ++k) {
      const int nr = r + kDr[k];
      const int nc = c + kDc[k];
      if (nr < 0 || nc < 0 || nr >= height || nc >= width) continue;
      const std::int32_t nb = nr * width + nc;
      const float there = cost[static_cast<std::size_t>(nb)];
      if (!std::isfinite(there)) continue;
      const float step = 0.5F * (here + there) * (k < 4 ? straight : diagonal);
      const float nd = d + step;
      if (nd < distance_[static_cast<std::size_t>(nb)]) {
        distance_[static_cast<std::size_t>(nb)] = nd;
        next_[static_cast<std::size_t>(nb)] = cell;
        open.push({nd, nb});
      }
    }
  }
}

bool RouteField::reachable(int row, int col) const {
  return std::isfinite(distance_[static_cast<std::size_t>(row) * width_ + col]);
}

std::vector<std::pair<int, int>> RouteField::route_from(int row, int col) const {
  std::vector<std::pair<int, int>> out;
  if (!reachable(row, col)) return out;
  std::int32_t cell = row * width_ + col;
  const std::size_t limit = distance_.size();
  while (out.size() <= limit) {
    out.emplace_back(cell / width_, cell % width_);
    const std::int32_t nx = next_[static_cast<std::size_t>(cell)];
    if (nx == cell) break;
    cell = nx;
  }
  return out;
}

}  // namespace harc::semantic_prior::detail
