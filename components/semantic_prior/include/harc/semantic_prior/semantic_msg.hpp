#pragma once
// Semantic maps and priors <-> their messages (idl/semantic.idl), the DDS side of the
// semantic_map_publisher and semantic_prior components.
//
// Row order: the core's grids (semantic_map.hpp, grid.hpp) count rows from the image's top;
// a message counts them from the origin as a ROS OccupancyGrid does (row 0 at origin.y, the
// image's bottom row; cell (ix, iy) at index iy · width + ix, what walker_arbitration reads).
// Every conversion flips the rows. The origin's yaw travels as the quaternion
// (0, 0, sin(yaw/2), cos(yaw/2)).
//
// map_from_msg refuses (nullopt, the reason in `why`) what must not reach a model: a side of 0
// or over kMaxGridSide, more than kMaxGridCells cells, a class layer of another size than
// width · height, a class index >= kNumClasses, a class table that disagrees with
// classes.hpp, a non-finite or non-positive resolution, a non-finite origin or a quaternion
// that is not a unit rotation about z.
#include <harc/base/time.hpp>

#include <harc/msg/semantic.hpp>

#include <optional>
#include <string>

#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

/// The map as a /semantic/map message, with the class table of classes.hpp.
harc_msgs::msg::SemanticMap map_to_msg(const SemanticMap& map, Time stamp,
                                       const std::string& frame_id);

/// The map a message carries, or nullopt with the reason (see above).
std::optional<SemanticMap> map_from_msg(const harc_msgs::msg::SemanticMap& m, std::string* why);

/// The priors of `map` as a /semantic/priors message over the map's grid, with `header`
/// (the map message's: the priors say which map they belong to).
/// @throws InvalidArgument when a layer's size is not the map's.
harc_msgs::msg::PriorLayers priors_to_msg(const PriorMaps& priors, const SemanticMap& map,
                                          const std_msgs::msg::Header& header);

/// The layers a /semantic/priors message carries (top row first, as PriorMaps), or nullopt
/// with the reason: a bad grid or a layer of another size than width · height.
std::optional<PriorMaps> priors_from_msg(const harc_msgs::msg::PriorLayers& m, std::string* why);

}  // namespace harc::semantic_prior
