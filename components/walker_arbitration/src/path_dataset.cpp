#include "harc/walker_arbitration/path_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {
namespace {

/// An index in [0, n) from the top bits (the same numbers with any standard library).
std::size_t draw_index(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::size_t>(static_cast<double>(rng() >> 11) * 0x1.0p-53 *
                                  static_cast<double>(n));
}

/// Fisher–Yates with draw_index (std::shuffle's draws are library-specific).
template <class T>
void seeded_shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[draw_index(rng, i)]);
}

}  // namespace

Maneuver label_segment(const Segment& segment, double turn_threshold) {
  HARC_THROW_UNLESS(turn_threshold > 0.0, turn_threshold);
  const double change = segment.back().theta - segment.front().theta;
  if (change > turn_threshold) return Maneuver::kLeft;
  if (change < -turn_threshold) return Maneuver::kRight;
  return Maneuver::kStraight;
}

std::vector<LabelledSegment> curve_segments(const ClothoidSpline& curve, double stride,
                                            double turn_threshold) {
  HARC_THROW_UNLESS(stride > 0.0, stride);
  std::vector<LabelledSegment> out;
  for (int k = 0;; ++k) {
    const auto segment = sample_segment(curve, k * stride);
    if (!segment) break;
    out.push_back({segment_features(*segment), label_segment(*segment, turn_threshold),
                   segment->back().theta - segment->front().theta});
  }
  return out;
}

PathSet generate_paths(const Roadmap& roadmap, const OccupancyMap& map,
                       const PathSetOptions& options) {
  HARC_THROW_UNLESS(options.paths >= 0 && options.min_distance >= 0.0 &&
                        options.segment_stride > 0.0 && options.turn_threshold > 0.0 &&
                        options.attempts_per_path >= 1,
                    options.paths, options.min_distance, options.segment_stride,
                    options.turn_threshold, options.attempts_per_path);
  HARC_THROW_UNLESS(roadmap.nodes.size() >= 2, roadmap.nodes.size());
  std::array<int, kManeuverCount> quota{};
  for (int c = 0; c < kManeuverCount; ++c)
    quota[static_cast<std::size_t>(c)] =
        options.paths / kManeuverCount + (c < options.paths % kManeuverCount ? 1 : 0);
  std::mt19937_64 rng(options.seed);
  PathSet set;
  const long max_attempts = static_cast<long>(options.paths) * options.attempts_per_path;
  while (static_cast<int>(set.paths.size()) < options.paths && set.attempts < max_attempts) {
    ++set.attempts;
    const Point2 a = roadmap.nodes[draw_index(rng, roadmap.nodes.size())];
    const Point2 b = roadmap.nodes[draw_index(rng, roadmap.nodes.size())];
    if (std::hypot(a.x - b.x, a.y - b.y) < options.min_distance) continue;
    ReferencePlan plan = plan_reference(roadmap, map, a, b);
    if (plan.status != PlanStatus::kOk) {
      ++set.plan_failures;
      continue;
    }
    // The path's class: the label of its most turning segment.
    double extreme = 0.0;
    for (const LabelledSegment& s :
         curve_segments(*plan.curve, options.segment_stride, options.turn_threshold))
      if (std::abs(s.heading_change) > std::abs(extreme)) extreme = s.heading_change;
    const Maneuver cls = extreme > options.turn_threshold    ? Maneuver::kLeft
                         : extreme < -options.turn_threshold ? Maneuver::kRight
                                                             : Maneuver::kStraight;
    int& count = set.paths_per_class[static_cast<std::size_t>(cls)];
    if (count >= quota[static_cast<std::size_t>(cls)]) continue;
    ++count;
    set.paths.push_back({std::move(*plan.curve), std::move(plan.waypoints), cls});
  }
  return set;
}

std::vector<LabelledSegment> balance_segments(std::vector<LabelledSegment> segments,
                                              std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::array<std::vector<LabelledSegment>, kManeuverCount> by_class;
  for (LabelledSegment& s : segments)
    by_class[static_cast<std::size_t>(s.label)].push_back(std::move(s));
  std::size_t rarest = by_class[0].size();
  for (const auto& c : by_class) rarest = std::min(rarest, c.size());
  std::vector<LabelledSegment> out;
  for (auto& c : by_class) {
    seeded_shuffle(c, rng);
    out.insert(out.end(), c.begin(), c.begin() + static_cast<std::ptrdiff_t>(rarest));
  }
  seeded_shuffle(out, rng);
  return out;
}

}  // namespace harc::walker_arbitration
