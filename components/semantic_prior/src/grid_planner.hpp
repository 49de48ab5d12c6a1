#pragma once
// The crowd simulation's route planner: Dijkstra from one goal cell over an 8-connected grid
// whose step cost is the mean of the two cells' costs per metre times the step length; a
// cost of +inf closes a cell. The field gives every cell's next step towards the goal.

#include <cstdint>
#include <limits>
#include <vector>

namespace harc::semantic_prior::detail {

constexpr float kClosed = std::numeric_limits<float>::infinity();

class RouteField {
 public:
  /// @param cost per-cell cost per metre (height·width, row-major; > 0 or kClosed).
  RouteField(const std::vector<float>& cost, int height, int width, double resolution, int goal_row,
             int goal_col);
  bool reachable(int row, int col) const;
  /// The cells from (row, col) to the goal, both included; empty when unreachable.
  std::vector<std::pair<int, int>> route_from(int row, int col) const;

 private:
  int width_;
  std::vector<float> distance_;
  std::vector<std::int32_t> next_;
};

}  // namespace harc::semantic_prior::detail
