#pragma once
// Tracks of people, the input of the ground-truth priors: positions in metres in the map's
// image frame — x to the right, y down, (0, 0) the top-left corner of the map image — so
// that cell (row, col) = (⌊y / resolution⌋, ⌊x / resolution⌋). Times in seconds.

#include <string>
#include <vector>

namespace harc::semantic_prior {

struct TrackPoint {
  double t = 0.0;  ///< s
  double x = 0.0;  ///< m, right
  double y = 0.0;  ///< m, down
};

struct Trajectory {
  int track_id = 0;
  std::string label;               ///< SDD's: Pedestrian, Biker, Skater, Cart, Car, Bus
  std::vector<TrackPoint> points;  ///< strictly increasing t
};

}  // namespace harc::semantic_prior
