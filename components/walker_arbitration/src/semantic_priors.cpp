#include "harc/walker_arbitration/semantic_priors.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

namespace harc::walker_arbitration {

namespace {

constexpr std::size_t kMaxPriorCells = std::size_t{1} << 24;

std::optional<std::size_t> cell_index(const SemanticPriors& g, Point2 p) {
  if (!(g.cell_size > 0.0) || !std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  const double fx = std::floor((p.x - g.origin.x) / g.cell_size);
  const double fy = std::floor((p.y - g.origin.y) / g.cell_size);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height)) return std::nullopt;
  return static_cast<std::size_t>(fy) * static_cast<std::size_t>(g.width) +
         static_cast<std::size_t>(fx);
}

}  // namespace

bool SemanticPriors::valid() const {
  if (!(cell_size > 0.0) || !std::isfinite(origin.x) || !std::isfinite(origin.y)) return false;
  if (width < 0 || height < 0) return false;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (n > kMaxPriorCells) return false;
  return (stop_probability.empty() || stop_probability.size() == n) &&
         (stairs.empty() || stairs.size() == n);
}

double SemanticPriors::stop_probability_at(Point2 p) const {
  const auto i = cell_index(*this, p);
  if (!i || *i >= stop_probability.size()) return 0.0;
  const double v = stop_probability[*i];
  return std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 1.0);
}

bool SemanticPriors::stairs_at(Point2 p) const {
  const auto i = cell_index(*this, p);
  return i && *i < stairs.size() && stairs[*i] != 0;
}

double reference_speed_factor(const SemanticPriors& priors, Point2 p, const PriorConfig& config) {
  const double factor = 1.0 - config.stop_slowdown * priors.stop_probability_at(p);
  return std::clamp(factor, config.min_speed_factor, 1.0);
}

}  // namespace harc::walker_arbitration
