#pragma once
// Plane geometry shared by the walker arbitration core: points and poses in the map frame
// (metres, radians, counter-clockwise positive), and the one angle wrap.

#include <cmath>

namespace harc::walker_arbitration {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  ///< heading, rad
};

/// `angle` wrapped into (−π, π]. std::remainder is exact, so wrapping never drifts.
inline double wrap_angle(double angle) {
  const double r = std::remainder(angle, 2.0 * M_PI);
  return r <= -M_PI ? r + 2.0 * M_PI : r;
}

}  // namespace harc::walker_arbitration
