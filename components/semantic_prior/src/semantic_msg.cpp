#include "harc/semantic_prior/semantic_msg.hpp"

#include <harc/base/check.hpp>
#include <harc/runtime/msg_time.hpp>

#include <cmath>
#include <cstdint>

#include "harc/semantic_prior/classes.hpp"
#include "harc/semantic_prior/grid.hpp"

namespace harc::semantic_prior {

namespace {

template <typename T>
std::optional<T> refuse(std::string* why, const std::string& reason) {
  if (why) *why = reason;
  return std::nullopt;
}

nav_msgs::msg::MapMetaData info_of(const SemanticMap& map, Time stamp) {
  nav_msgs::msg::MapMetaData info;
  info.map_load_time(to_msg(stamp));
  info.resolution(static_cast<float>(map.resolution));
  info.width(static_cast<std::uint32_t>(map.width));
  info.height(static_cast<std::uint32_t>(map.height));
  info.origin().position().x(map.origin.x);
  info.origin().position().y(map.origin.y);
  info.origin().orientation().z(std::sin(map.origin.yaw / 2.0));
  info.origin().orientation().w(std::cos(map.origin.yaw / 2.0));
  return info;
}

/// The grid of `info`, or the reason it is refused. Fills width, height, resolution, origin.
std::optional<SemanticMap> grid_from_info(const nav_msgs::msg::MapMetaData& info,
                                          std::string* why) {
  const std::uint64_t w = info.width(), h = info.height();
  if (w == 0 || h == 0 || w > kMaxGridSide || h > kMaxGridSide || w * h > kMaxGridCells)
    return refuse<SemanticMap>(why, str("grid ", w, " x ", h, " empty or over ", kMaxGridSide,
                                        " a side / ", kMaxGridCells, " cells"));
  const double res = info.resolution();
  if (!std::isfinite(res) || res <= 0.0)
    return refuse<SemanticMap>(why, str("resolution ", res, " is not a positive number"));
  const auto& p = info.origin().position();
  const auto& q = info.origin().orientation();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(q.z()) ||
      !std::isfinite(q.w()) || !std::isfinite(q.x()) || !std::isfinite(q.y()))
    return refuse<SemanticMap>(why, "origin is not finite");
  const double norm = std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w());
  if (std::abs(q.x()) > 1e-6 || std::abs(q.y()) > 1e-6 || std::abs(norm - 1.0) > 1e-3)
    return refuse<SemanticMap>(why, "origin orientation is not a unit rotation about z");
  SemanticMap map;
  map.width = static_cast<int>(w);
  map.height = static_cast<int>(h);
  map.resolution = res;
  map.origin = {p.x(), p.y(), 2.0 * std::atan2(q.z(), q.w())};
  return map;
}

/// Copies `rows` of `width` values, flipping their order (top-first <-> origin-first).
template <class Out, class In>
void copy_flipped(const In& in, int width, int height, Out& out) {
  out.resize(in.size());
  for (int r = 0; r < height; ++r) {
    const std::size_t src = static_cast<std::size_t>(r) * width;
    const std::size_t dst = static_cast<std::size_t>(height - 1 - r) * width;
    std::copy(in.begin() + static_cast<std::ptrdiff_t>(src),
              in.begin() + static_cast<std::ptrdiff_t>(src + width),
              out.begin() + static_cast<std::ptrdiff_t>(dst));
  }
}

}  // namespace

harc_msgs::msg::SemanticMap map_to_msg(const SemanticMap& map, Time stamp,
                                       const std::string& frame_id) {
  validate(map);
  harc_msgs::msg::SemanticMap m;
  m.header().stamp(to_msg(stamp));
  m.header().frame_id(frame_id);
  m.info(info_of(map, stamp));
  copy_flipped(map.cells, map.width, map.height, m.classes());
  for (const auto& name : class_names()) m.class_names().push_back(name);
  return m;
}

std::optional<SemanticMap> map_from_msg(const harc_msgs::msg::SemanticMap& m, std::string* why) {
  auto map = grid_from_info(m.info(), why);
  if (!map) return map;
  const std::size_t cells = static_cast<std::size_t>(map->width) * map->height;
  if (m.classes().size() != cells)
    return refuse<SemanticMap>(why, str("class layer holds ", m.classes().size(),
                                        " cells, the grid ", map->width, " x ", map->height));
  const auto& names = m.class_names();
  if (names.size() > static_cast<std::size_t>(kNumClasses))
    return refuse<SemanticMap>(why, str(names.size(), " class names, at most ", kNumClasses));
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != class_name(static_cast<int>(i)))
      return refuse<SemanticMap>(why, str("class ", i, " is named '", names[i], "', expected '",
                                          class_name(static_cast<int>(i)), "'"));
  }
  const std::size_t known = names.empty() ? kNumClasses : names.size();
  for (std::size_t i = 0; i < cells; ++i) {
    if (m.classes()[i] >= known) {
      const std::size_t row_from_origin = i / map->width;
      return refuse<SemanticMap>(
          why, str("cell (x=", i % map->width, ", y=", row_from_origin, ") holds class ",
                   int{m.classes()[i]}, ", only ", known, " classes are known"));
    }
  }
  copy_flipped(m.classes(), map->width, map->height, map->cells);
  return map;
}

harc_msgs::msg::PriorLayers priors_to_msg(const PriorMaps& priors, const SemanticMap& map,
                                          const std_msgs::msg::Header& header) {
  const std::size_t cells = static_cast<std::size_t>(map.width) * map.height;
  for (const FloatGrid* g : {&priors.occupancy, &priors.stop, &priors.speed})
    HARC_THROW_UNLESS(g->width == map.width && g->height == map.height && g->size() == cells,
                      g->width, g->height, map.width, map.height);
  harc_msgs::msg::PriorLayers m;
  m.header(header);
  m.info(info_of(map, from_msg(header.stamp())));
  copy_flipped(priors.occupancy.values, map.width, map.height, m.occupancy());
  copy_flipped(priors.stop.values, map.width, map.height, m.stop());
  copy_flipped(priors.speed.values, map.width, map.height, m.speed());
  return m;
}

std::optional<PriorMaps> priors_from_msg(const harc_msgs::msg::PriorLayers& m, std::string* why) {
  const auto grid = grid_from_info(m.info(), why);
  if (!grid) return std::nullopt;
  const std::size_t cells = static_cast<std::size_t>(grid->width) * grid->height;
  if (m.occupancy().size() != cells || m.stop().size() != cells || m.speed().size() != cells)
    return refuse<PriorMaps>(
        why, str("layers of ", m.occupancy().size(), " / ", m.stop().size(), " / ",
                 m.speed().size(), " cells, the grid ", grid->width, " x ", grid->height));
  PriorMaps p{FloatGrid(grid->height, grid->width), FloatGrid(grid->height, grid->width),
              FloatGrid(grid->height, grid->width)};
  copy_flipped(m.occupancy(), grid->width, grid->height, p.occupancy.values);
  copy_flipped(m.stop(), grid->width, grid->height, p.stop.values);
  copy_flipped(m.speed(), grid->width, grid->height, p.speed.values);
  return p;
}

}  // namespace harc::semantic_prior
