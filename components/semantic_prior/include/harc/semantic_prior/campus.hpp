#pragma once
// The synthetic campus (docs/semantic_prior.md, "Synthetic campus"): seeded semantic maps of
// university-campus scenes in the manner of the Stanford Drone Dataset's, with all 13 classes
// — buildings with entrances, sidewalks, roads with crossings and intersection zones, bike
// lanes, grass, trees, parking, sitting areas, stairs, shade, obstacles — drawn from one of
// several layout families, each with random parameters, then turned by one of the 8 rotations
// and mirrorings of the square, so a model must read the classes rather than remember where a
// layout puts things. The places where people come from and go to are returned with the map.

#include <cstdint>
#include <string>
#include <vector>

#include "harc/semantic_prior/random.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

enum class PlaceKind : std::uint8_t { kEntrance, kParking, kSitting, kBorder };
const char* place_kind_name(PlaceKind kind);

/// A cell agents route to or from.
struct Place {
  PlaceKind kind = PlaceKind::kBorder;
  int row = 0;
  int col = 0;
  double popularity = 1.0;  ///< relative weight when an agent picks a destination
};

struct CampusScene {
  std::string layout;  ///< the family's name
  SemanticMap map;
  std::vector<Place> places;
};

struct CampusConfig {
  int size = 256;                          ///< cells a side, 64..2048
  double resolution = kDefaultResolution;  ///< m per cell
};

/// The layout family names, in a fixed order (≥ 8).
const std::vector<std::string>& campus_layouts();

/// One scene of family `layout` drawn from `rng`.
/// @throws InvalidArgument for an unknown family or a size out of range.
CampusScene generate_campus(const std::string& layout, const CampusConfig& config, Rng& rng);

}  // namespace harc::semantic_prior
