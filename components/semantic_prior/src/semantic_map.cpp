#include "harc/semantic_prior/semantic_map.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>
#include <harc/base/yaml.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

#include "harc/semantic_prior/grid.hpp"
#include "index_png.hpp"
#include "number_text.hpp"

namespace harc::semantic_prior {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string resolve(const std::string& yaml_path, const std::string& image) {
  const std::filesystem::path p(image);
  if (p.is_absolute()) return image;
  return (std::filesystem::path(yaml_path).parent_path() / p).string();
}

}  // namespace

std::vector<std::size_t> SemanticMap::class_histogram() const {
  std::vector<std::size_t> h(kNumClasses, 0);
  for (std::uint8_t c : cells) {
    if (c < kNumClasses) ++h[c];
  }
  return h;
}

void validate(const SemanticMap& map) {
  HARC_THROW_UNLESS(
      map.width >= 1 && map.height >= 1 && map.width <= kMaxGridSide && map.height <= kMaxGridSide,
      map.width, map.height, kMaxGridSide);
  const std::size_t n = static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height);
  HARC_THROW_UNLESS(n <= kMaxGridCells, n, kMaxGridCells);
  HARC_THROW_UNLESS(map.cells.size() == n, map.cells.size(), n);
  HARC_THROW_UNLESS(std::isfinite(map.resolution) && map.resolution > 0.0, map.resolution);
  HARC_THROW_UNLESS(
      std::isfinite(map.origin.x) && std::isfinite(map.origin.y) && std::isfinite(map.origin.yaw),
      map.origin.x, map.origin.y, map.origin.yaw);
  for (std::size_t i = 0; i < n; ++i) {
    if (map.cells[i] >= kNumClasses) {
      const int row = static_cast<int>(i / map.width);
      const int col = static_cast<int>(i % map.width);
      const int value = map.cells[i];
      const bool known_class = false;
      HARC_THROW_UNLESS(known_class, row, col, value);
    }
  }
}

SemanticMap read_semantic_map(const std::string& yaml_path) {
  const yaml::Node root = yaml::load_file(yaml_path);
  root.expect_map(
      "{image: map.png, resolution: 0.4, origin: [0, 0, 0], classes: {0: pedestrian "
      "area, ...}}");
  root.allow_keys({"image", "resolution", "origin", "classes"});

  SemanticMap map;
  const yaml::Node image_node = root.at("image");
  const std::string image = image_node.as_string();
  if (image.empty()) image_node.fail("must name a PNG image of class indices");

  if (const auto res = root.find("resolution")) {
    map.resolution = res->as_double();
    if (!(map.resolution > 0.0)) res->fail("must be > 0 (metres per pixel)");
  }
  if (const auto origin = root.find("origin")) {
    origin->expect_sequence("[x, y, yaw]");
    if (origin->size() != 3)
      origin->fail(str("has ", origin->size(), " values; expected [x, y, yaw]"));
    map.origin = {(*origin)[0].as_double(), (*origin)[1].as_double(), (*origin)[2].as_double()};
  }

  // The class table: index → name, every name the one of classes.hpp.
  const yaml::Node classes = root.at("classes");
  classes.expect_map("{0: pedestrian area, 1: vehicle road, ...}");
  std::vector<bool> listed(256, false);
  const auto entries = classes.entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const yaml::Node key = classes.key_node(i);
    const std::int64_t index = key.as_int(0, 255);
    if (index >= kNumClasses) {
      key.fail(str("class index ", index, "; the classes are 0..", kNumClasses - 1));
    }
    const std::string name = entries[i].second.as_string();
    if (lower(name) != class_name(static_cast<int>(index))) {
      entries[i].second.fail(str("class ", index, " is '", class_name(static_cast<int>(index)),
                                 "', not '", name, "'"));
    }
    listed[static_cast<std::size_t>(index)] = true;
  }

  const std::string image_path = resolve(yaml_path, image);
  detail::IndexImage img;
  try {
    img = detail::read_index_png(image_path);
  } catch (const Error& e) {
    image_node.fail(e.what());
  }
  map.width = img.width;
  map.height = img.height;
  map.cells = std::move(img.pixels);
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    const int value = map.cells[i];
    if (value >= kNumClasses || !listed[static_cast<std::size_t>(value)]) {
      const std::size_t x = i % static_cast<std::size_t>(map.width);
      const std::size_t y = i / static_cast<std::size_t>(map.width);
      const std::string why = value >= kNumClasses
                                  ? str("the classes are 0..", kNumClasses - 1)
                                  : str("the class table of ", yaml_path, " does not list it");
      throw ConfigError(
          str(image_path, ": pixel (x=", x, ", y=", y, ") holds class ", value, "; ", why));
    }
  }
  return map;
}

void write_semantic_map(const SemanticMap& map, const std::string& yaml_path,
                        const MapWriteOptions& options) {
  validate(map);
  const std::string image = options.image.empty()
                                ? std::filesystem::path(yaml_path).stem().string() + ".png"
                                : options.image;
  detail::IndexImage img;
  img.width = map.width;
  img.height = map.height;
  img.pixels = map.cells;
  detail::write_index_png(resolve(yaml_path, image), img, options.palette);

  std::ostringstream y;
  y << "image: " << image << "\n";
  y << "resolution: " << detail::number_text(map.resolution) << "\n";
  y << "origin: [" << detail::number_text(map.origin.x) << ", " << detail::number_text(map.origin.y)
    << ", " << detail::number_text(map.origin.yaw) << "]\n";
  y << "classes:\n";
  for (int c = 0; c < kNumClasses; ++c) y << "  " << c << ": " << class_name(c) << "\n";
  std::ofstream out(yaml_path, std::ios::trunc);
  out << y.str();
  out.close();
  if (!out) throw IoError(str(yaml_path, ": cannot write the map file"));
}

}  // namespace harc::semantic_prior
