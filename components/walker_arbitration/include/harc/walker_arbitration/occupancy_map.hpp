#pragma once
// Occupancy grids in the ROS map_server format, with an optional layer of dangerous cells
// (stairs), and the clearance field the planners keep their margin with.
//
// A map is a YAML file naming an image (docs/walker_arbitration.md, "Maps"):
//
//   image: department_floor.pgm      # PGM (P5/P2) or PNG, relative to this file's folder
//   resolution: 0.05                 # m per cell, > 0
//   origin: [-1.0, -2.0, 0.0]        # pose of the lower-left corner of the image: x, y, yaw
//   occupied_thresh: 0.65            # 0 ≤ free_thresh < occupied_thresh ≤ 1
//   free_thresh: 0.196
//   negate: 0                        # 0/1 (or false/true)
//   mode: trinary                    # optional: trinary (default) | scale
//   dangerous: department_stairs.pgm # optional, harc's: same size, non-black = dangerous
//
// As ROS 2's map_server: a pixel's shade is the mean of its colour channels (in trinary mode
// the alpha channel averaged in as one more) over the image's maximum (the PGM maxval; 255 or
// 65535 for PNG); p = 1 − shade (p = shade when negate); p > occupied_thresh is occupied,
// p < free_thresh free, anything else unknown (in scale mode a pixel that is not opaque is
// unknown, and the occupancy value between the thresholds is scaled to 0–100). The image's top
// row is the map's last row: cell (x, y) counts x from the left, y from the bottom, as
// nav_msgs/OccupancyGrid does.
//
// Every input is bounded: the YAML file by yaml::load_file, the images by harc::read_file at
// kMaxMapImageBytes, and an image header announcing more than kMaxMapSide cells a side or
// kMaxMapCells in all is refused before decoding. Every mistake is a harc::ConfigError
// "file:line:col: key: why" pointing into the YAML file.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

enum class CellState : std::uint8_t { kFree, kOccupied, kUnknown };

/// A cell: x along the map's x axis (image column), y from the bottom row up.
struct CellIndex {
  int x = 0;
  int y = 0;
};

/// Where the grid lies in the map frame.
struct MapGeometry {
  int width = 0;            ///< cells along x
  int height = 0;           ///< cells along y
  double resolution = 0.0;  ///< m per cell
  Pose2 origin;             ///< the outer corner of cell (0, 0) and the grid's rotation
};

constexpr int kMaxMapSide = 16384;
/// 2^26 cells (8192², a 410 m square at 5 cm): with the clearance field about 400 MB.
constexpr std::size_t kMaxMapCells = std::size_t{1} << 26;
constexpr std::size_t kMaxMapImageBytes = std::size_t{256} << 20;

class OccupancyMap {
 public:
  /// Reads a map_server YAML file and its image(s).
  /// @throws ConfigError (file:line:col) for anything malformed, missing or out of range.
  static OccupancyMap load(const std::string& yaml_path);

  /// A map from values: `cells` row by row from the bottom (index y·width + x); `dangerous`
  /// empty (no layer) or one entry per cell, non-zero = dangerous.
  /// @throws InvalidArgument for sizes that do not match or exceed the bounds, a resolution
  ///         that is not positive, a non-finite origin.
  OccupancyMap(MapGeometry geometry, std::vector<CellState> cells,
               std::vector<std::uint8_t> dangerous = {});

  const MapGeometry& geometry() const { return geometry_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }
  double resolution() const { return geometry_.resolution; }
  /// The YAML file it was loaded from ("" when made from values).
  const std::string& source() const { return source_; }

  bool contains(CellIndex c) const;
  /// The cell holding p; nullopt outside the grid. @throws InvalidArgument for a non-finite p.
  std::optional<CellIndex> cell_at(Point2 p) const;
  /// The centre of cell c in the map frame.
  Point2 center(CellIndex c) const;

  // Cell queries. @throws InvalidArgument for a cell outside the grid.
  CellState state(CellIndex c) const;
  bool is_free(CellIndex c) const { return state(c) == CellState::kFree; }
  bool is_occupied(CellIndex c) const { return state(c) == CellState::kOccupied; }
  bool is_unknown(CellIndex c) const { return state(c) == CellState::kUnknown; }
  bool is_dangerous(CellIndex c) const;
  /// Distance from the centre of c to the centre of the nearest cell that is not free
  /// (occupied or unknown; outside the grid counts as not free), m; 0 for such a cell.
  double clearance(CellIndex c) const;

  // Point queries: outside the grid is unknown, not dangerous, clearance 0.
  CellState state_at(Point2 p) const;
  bool free_at(Point2 p) const { return state_at(p) == CellState::kFree; }
  bool dangerous_at(Point2 p) const;
  double clearance_at(Point2 p) const;

  bool has_dangerous_layer() const { return !dangerous_.empty(); }
  /// nav_msgs/OccupancyGrid data: 0 free, 100 occupied, −1 unknown (scale mode: 0–100).
  const std::vector<std::int8_t>& occupancy() const { return occupancy_; }

 private:
  std::size_t index(CellIndex c) const;
  void compute_clearance();

  MapGeometry geometry_;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  std::vector<CellState> cells_;
  std::vector<std::uint8_t> dangerous_;
  std::vector<std::int8_t> occupancy_;
  std::vector<float> clearance_;
  std::string source_;
};

}  // namespace harc::walker_arbitration
