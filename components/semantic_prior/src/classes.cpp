#include "harc/semantic_prior/classes.hpp"

#include <harc/base/check.hpp>

namespace harc::semantic_prior {

const std::array<std::string, kNumClasses>& class_names() {
  static const std::array<std::string, kNumClasses> kNames = {
      "pedestrian area", "vehicle road", "bicycle road",     "grass",   "tree foliage",
      "building",        "entrance",     "obstacle",         "parking", "sitting area",
      "stairs",          "shaded area",  "intersection zone"};
  return kNames;
}

const std::string& class_name(int index) {
  HARC_THROW_UNLESS(index >= 0 && index < kNumClasses, index);
  return class_names()[static_cast<std::size_t>(index)];
}

std::uint8_t to_nine_classes(std::uint8_t index) {
  HARC_THROW_UNLESS(index < kNumClasses, static_cast<int>(index));
  switch (static_cast<SemanticClass>(index)) {
    case SemanticClass::kSittingArea:
    case SemanticClass::kStairs:
    case SemanticClass::kShadedArea:
      return static_cast<std::uint8_t>(SemanticClass::kPedestrianArea);
    case SemanticClass::kIntersectionZone:
      return static_cast<std::uint8_t>(SemanticClass::kVehicleRoad);
    default: return index;
  }
}

std::vector<std::uint8_t> to_nine_classes(const std::vector<std::uint8_t>& cells) {
  std::vector<std::uint8_t> out(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) out[i] = to_nine_classes(cells[i]);
  return out;
}

const std::array<Colour, kNumClasses>& class_colours() {
  // B, G, R: paved grey, road dark, bike lane red-brown, grass green, foliage dark green,
  // building brown, entrance yellow, obstacle black, parking blue-grey, sitting orange,
  // stairs purple, shade blue, intersection white.
  static const std::array<Colour, kNumClasses> kColours = {{{190, 190, 190},
                                                            {70, 70, 70},
                                                            {60, 80, 170},
                                                            {80, 180, 90},
                                                            {30, 100, 30},
                                                            {60, 90, 140},
                                                            {40, 220, 250},
                                                            {10, 10, 10},
                                                            {150, 120, 100},
                                                            {40, 150, 250},
                                                            {160, 60, 150},
                                                            {170, 130, 90},
                                                            {245, 245, 245}}};
  return kColours;
}

}  // namespace harc::semantic_prior
