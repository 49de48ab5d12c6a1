#include "harc/walker_arbitration/confidence.hpp"

#include <algorithm>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {

std::optional<std::array<bool, kManeuverCount>> normal_maneuvers(
    const BehaviourGrid* grid, Point2 p, double heading, const NeighbourhoodConfig& config) {
  HARC_THROW_UNLESS(
      config.radius_cells >= 0 && config.radius_cells <= 8 && config.max_heading_mismatch >= 0,
      config.radius_cells, config.max_heading_mismatch);
  if (grid == nullptr || !(grid->cell_size > 0.0) || !std::isfinite(p.x) || !std::isfinite(p.y) ||
      !std::isfinite(heading))
    return std::nullopt;
  const double fx = std::floor((p.x - grid->origin.x) / grid->cell_size);
  const double fy = std::floor((p.y - grid->origin.y) / grid->cell_size);
  if (fx < 0 || fy < 0 || fx >= grid->width || fy >= grid->height) return std::nullopt;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy), r = config.radius_cells;
  std::array<bool, kManeuverCount> normal{};
  bool any_entry = false;
  for (int y = std::max(0, cy - r); y <= std::min(grid->height - 1, cy + r); ++y) {
    for (int x = std::max(0, cx - r); x <= std::min(grid->width - 1, cx + r); ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * grid->width + x;
      if (i >= grid->cells.size()) continue;  // a short grid: as if empty there
      for (const BehaviourEntry& e : grid->cells[i]) {
        any_entry = true;
        if (std::fabs(wrap_angle(e.heading - heading)) <= config.max_heading_mismatch)
          normal[static_cast<std::size_t>(e.maneuver)] = true;
      }
    }
  }
  if (!any_entry) return std::nullopt;
  return normal;
}

NeighbourhoodIndex::NeighbourhoodIndex(const BehaviourGrid& grid, const NeighbourhoodConfig& config)
    : origin_(grid.origin),
      cell_size_(grid.cell_size),
      width_(grid.width),
      height_(grid.height),
      max_mismatch_(config.max_heading_mismatch) {
  HARC_THROW_UNLESS(
      config.radius_cells >= 0 && config.radius_cells <= 8 && config.max_heading_mismatch >= 0,
      config.radius_cells, config.max_heading_mismatch);
  if (!(cell_size_ > 0.0) || width_ <= 0 || height_ <= 0) {
    width_ = height_ = 0;  // answers nullopt everywhere, as for no grid
    return;
  }
  cells_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  const int r = config.radius_cells;
  for (int cy = 0; cy < height_; ++cy) {
    for (int cx = 0; cx < width_; ++cx) {
      Cell& out = cells_[static_cast<std::size_t>(cy) * width_ + cx];
      for (int y = std::max(0, cy - r); y <= std::min(height_ - 1, cy + r); ++y) {
        for (int x = std::max(0, cx - r); x <= std::min(width_ - 1, cx + r); ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * width_ + x;
          if (i >= grid.cells.size()) continue;
          for (const BehaviourEntry& e : grid.cells[i]) {
            if (!std::isfinite(e.heading)) continue;
            out.any = true;
            out.headings[static_cast<std::size_t>(e.maneuver) % kManeuverCount].push_back(
                wrap_angle(e.heading));
          }
        }
      }
      for (auto& h : out.headings) std::sort(h.begin(), h.end());
    }
  }
}

std::optional<std::array<bool, kManeuverCount>> NeighbourhoodIndex::normal_maneuvers(
    Point2 p, double heading) const {
  if (width_ == 0 || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(heading))
    return std::nullopt;
  const double fx = std::floor((p.x - origin_.x) / cell_size_);
  const double fy = std::floor((p.y - origin_.y) / cell_size_);
  if (fx < 0 || fy < 0 || fx >= width_ || fy >= height_) return std::nullopt;
  const Cell& cell = cells_[static_cast<std::size_t>(fy) * width_ + static_cast<std::size_t>(fx)];
  if (!cell.any) return std::nullopt;
  const double theta = wrap_angle(heading);
  std::array<bool, kManeuverCount> normal{};
  for (int c = 0; c < kManeuverCount; ++c) {
    const std::vector<double>& h = cell.headings[static_cast<std::size_t>(c)];
    if (h.empty()) continue;
    const auto it = std::lower_bound(h.begin(), h.end(), theta);
    double best =
        std::min(std::fabs(wrap_angle(h.front() - theta)), std::fabs(wrap_angle(h.back() - theta)));
    if (it != h.end()) best = std::min(best, std::fabs(wrap_angle(*it - theta)));
    if (it != h.begin()) best = std::min(best, std::fabs(wrap_angle(*(it - 1) - theta)));
    normal[static_cast<std::size_t>(c)] = best <= max_mismatch_;
  }
  return normal;
}

double normal_confidence(const std::array<bool, kManeuverCount>& normal,
                         const std::array<double, kManeuverCount>& probabilities) {
  double sum = 0.0;
  for (int c = 0; c < kManeuverCount; ++c) {
    const double pc = probabilities[static_cast<std::size_t>(c)];
    if (!std::isfinite(pc)) return 0.0;
    if (normal[static_cast<std::size_t>(c)]) sum += pc;
  }
  return std::clamp(sum, 0.0, 1.0);
}

ConfidenceFilter::ConfidenceFilter(double time_constant_s, double initial)
    : time_constant_s_(time_constant_s), value_(std::clamp(initial, 0.0, 1.0)) {
  HARC_THROW_UNLESS(time_constant_s >= 0 && std::isfinite(time_constant_s), time_constant_s);
}

double ConfidenceFilter::update(double epsilon, double dt) {
  if (!std::isfinite(epsilon) || !(dt > 0.0) || !std::isfinite(dt)) return value_;
  const double target = std::clamp(epsilon, 0.0, 1.0);
  const double gain = time_constant_s_ > 0.0 ? 1.0 - std::exp(-dt / time_constant_s_) : 1.0;
  value_ += gain * (target - value_);
  return value_;
}

void ConfidenceFilter::reset(double value) { value_ = std::clamp(value, 0.0, 1.0); }

}  // namespace harc::walker_arbitration
