#pragma once
// The 13 semantic classes of thesis ch. 3 (semapp2) and their indices in a map image. The
// semapp baseline used the first 9 (0–8); `to_nine_classes` folds the 4 newer ones into those
// for the 9-vs-13 ablation.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace harc::semantic_prior {

enum class SemanticClass : std::uint8_t {
  kPedestrianArea = 0,
  kVehicleRoad = 1,
  kBicycleRoad = 2,
  kGrass = 3,
  kTreeFoliage = 4,
  kBuilding = 5,
  kEntrance = 6,
  kObstacle = 7,
  kParking = 8,
  kSittingArea = 9,
  kStairs = 10,
  kShadedArea = 11,
  kIntersectionZone = 12,
};

constexpr int kNumClasses = 13;
constexpr int kNumBaselineClasses = 9;

/// The names written in a map's YAML `classes` table, index → name ("pedestrian area", …).
const std::array<std::string, kNumClasses>& class_names();
/// The name of class index `index`. @throws InvalidArgument for index ≥ kNumClasses.
const std::string& class_name(int index);

/// Folds a 13-class index into the semapp baseline's 9: sitting area, stairs and shaded area
/// become pedestrian area (they are walkable paved ground), intersection zone becomes vehicle
/// road (a crossing is painted on the road). Indices 0–8 are unchanged.
/// @throws InvalidArgument for index ≥ kNumClasses.
std::uint8_t to_nine_classes(std::uint8_t index);
/// `to_nine_classes` over a whole map.
std::vector<std::uint8_t> to_nine_classes(const std::vector<std::uint8_t>& cells);

/// The colour each class is drawn in (heatmap backgrounds, palette PNGs, previews), B, G, R.
struct Colour {
  std::uint8_t b = 0;
  std::uint8_t g = 0;
  std::uint8_t r = 0;
};
const std::array<Colour, kNumClasses>& class_colours();

}  // namespace harc::semantic_prior
