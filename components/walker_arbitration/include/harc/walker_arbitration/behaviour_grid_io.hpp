#pragma once
// Building the behavioural map from trajectories (thesis §4.4 step 3) and its file.
//
// Each trajectory crossing a cell adds one entry there: the label (path_dataset.hpp) of its
// 1.1 m segment centred on the middle of its passage through the cell (clamped to the
// curve), and the circular mean of its headings inside the cell. A trajectory that leaves a
// cell and comes back adds a second entry.
//
// File (text, UTF-8, one record a line; `#` starts a comment line):
//
//   harc-behaviour-grid 1                 # magic and version: the first line, exactly
//   origin -1.5 -2.0                      # lower-left corner of cell (0, 0), map frame, m
//   cell_size 1                           # m, > 0
//   size 41 25                            # cells along x, along y
//   cell 3 7 L90 S-179 R0                 # ix iy, then entries: class letter L/R/S and the
//                                         # heading in whole degrees, −180 … 180
//
// Headings are kept to 1° (the grid's 1 m cells make finer meaningless; it halves the file).
// A cell listed twice, out of range, a bad entry, a missing header line or a limit exceeded
// is a harc::ConfigError "file:line: why".

#include <cstddef>
#include <string>

#include "harc/walker_arbitration/maneuver.hpp"
#include "harc/walker_arbitration/occupancy_map.hpp"

namespace harc::walker_arbitration {

constexpr int kBehaviourGridVersion = 1;
constexpr std::size_t kMaxBehaviourGridBytes = std::size_t{64} << 20;
constexpr std::size_t kMaxBehaviourGridCells = 10'000'000;
constexpr std::size_t kMaxBehaviourEntriesPerCell = 1'000'000;

/// An empty grid of `cell_size` cells covering the map's bounding box.
/// @throws InvalidArgument unless cell_size > 0; ConfigError beyond kMaxBehaviourGridCells.
BehaviourGrid make_behaviour_grid(const OccupancyMap& map, double cell_size = 1.0);

/// Adds the entries of one trajectory (header above); parts outside the grid add nothing.
void add_trajectory(BehaviourGrid& grid, const ClothoidSpline& curve, double turn_threshold);

/// The file text of `grid` (cells in row-major order, empty cells left out).
std::string format_behaviour_grid(const BehaviourGrid& grid);
/// Parses file text; `name` prefixes the errors. @throws ConfigError "name:line: why".
BehaviourGrid parse_behaviour_grid(const std::string& text, const std::string& name);

/// @throws IoError when the file cannot be written.
void write_behaviour_grid(const BehaviourGrid& grid, const std::string& path);
/// @throws ConfigError (file:line), IoError/FormatError from harc::read_file.
BehaviourGrid read_behaviour_grid(const std::string& path);

}  // namespace harc::walker_arbitration
