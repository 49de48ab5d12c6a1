#pragma once
// A semantic map: one class index (classes.hpp) per cell, in the map_server manner of a YAML
// file naming an image (docs/semantic_prior.md, "Formats"):
//
//   image: campus_000.png    # 8-bit single-channel PNG of class indices (a palette PNG is
//                            # accepted: its palette indices are the classes), relative to
//                            # this file's folder
//   resolution: 0.4          # m per pixel, > 0; 0.4 when left out (the thesis's maps)
//   origin: [0.0, 0.0, 0.0]  # pose of the image's lower-left corner: x, y (m), yaw (rad);
//                            # [0, 0, 0] when left out
//   classes:                 # index → name, as classes.hpp; every index the image uses
//     0: pedestrian area     # must be listed, every name must be the one of its index
//     1: vehicle road
//     …
//
// Cells are row-major with row 0 the image's top row (the layout of the prior .npy arrays,
// which are H × W over the same pixels). A ROS OccupancyGrid counts rows from the bottom; the
// component flips when it fills a message.
//
// Every mistake is a harc::ConfigError naming the YAML file and line ("file:line:col: key:
// why"), or the image and the pixel ("image.png: pixel (x=3, y=7) holds class 13; …").

#include <cstdint>
#include <string>
#include <vector>

#include "harc/semantic_prior/classes.hpp"

namespace harc::semantic_prior {

constexpr double kDefaultResolution = 0.4;

struct MapOrigin {
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad
};

struct SemanticMap {
  int width = 0;
  int height = 0;
  double resolution = kDefaultResolution;  ///< m per cell
  MapOrigin origin;
  std::vector<std::uint8_t> cells;  ///< height · width class indices, row 0 the top row

  std::uint8_t at(int row, int col) const {
    return cells[static_cast<std::size_t>(row) * width + col];
  }
  /// Cells of each class, indexed by class.
  std::vector<std::size_t> class_histogram() const;
};

/// @throws InvalidArgument unless the sides are within the grid bounds, cells has
///         width·height entries, each < kNumClasses, the resolution is finite and > 0 and the
///         origin finite (the message names the first bad cell).
void validate(const SemanticMap& map);

/// Reads a map YAML file and its image. @throws ConfigError as described above.
SemanticMap read_semantic_map(const std::string& yaml_path);

struct MapWriteOptions {
  /// The image file name, relative to the YAML file's folder; "" = the YAML file's stem + ".png".
  std::string image;
  /// Write a palette PNG (class_colours(); viewable) instead of greyscale indices.
  bool palette = false;
};

/// Writes the YAML file and the image beside it. @throws InvalidArgument (validate),
/// IoError when a file cannot be written.
void write_semantic_map(const SemanticMap& map, const std::string& yaml_path,
                        const MapWriteOptions& options = {});

}  // namespace harc::semantic_prior
