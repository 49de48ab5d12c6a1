#pragma once
// What the offline behavioural map and the online controller share (thesis §4.4–4.5):
// the three manoeuvre classes, the segment features fed to Net1 (Eq. 4.2–4.3), the
// classifier seen by the controller, and the 1 m behaviour grid.
//
// Features (Eq. 4.2–4.3): a segment is n = 12 samples at δs = 0.1 m along a path; sample i
// contributes [x_i − x_1, y_i − y_1, cos θ_i, sin θ_i, κ_i]. The 60 inputs are stored channel
// by channel (all 12 x offsets, then all y offsets, cos θ, sin θ, κ), the layout of a 1-D
// convolution's input of 5 channels × 12 positions.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "harc/walker_arbitration/clothoid_spline.hpp"
#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

/// The classes of a sub-trajectory, in the order of Net2's outputs.
enum class Maneuver : std::uint8_t { kLeft = 0, kRight = 1, kStraight = 2 };
constexpr int kManeuverCount = 3;
const char* to_string(Maneuver m);

constexpr int kSegmentSamples = 12;                                      ///< n
constexpr double kSegmentStep = 0.1;                                     ///< δs, m
constexpr double kSegmentLength = kSegmentStep * (kSegmentSamples - 1);  ///< 1.1 m
constexpr int kFeatureChannels = 5;                                ///< x, y, cos θ, sin θ, κ
constexpr int kFeatureCount = kFeatureChannels * kSegmentSamples;  ///< 60

/// One sample of a segment (map frame; θ continuous along the segment).
struct SegmentSample {
  double x = 0.0, y = 0.0, theta = 0.0, kappa = 0.0;
};
using Segment = std::array<SegmentSample, kSegmentSamples>;
using SegmentFeatures = std::array<float, kFeatureCount>;

/// Eq. 4.2–4.3 in the channel-major layout above.
/// @throws InvalidArgument for a non-finite sample
SegmentFeatures segment_features(const Segment& segment);

/// The segment of `curve` from arc length s_begin: samples at s_begin + i·δs.
/// nullopt when it does not fit (s_begin < 0 or s_begin + 1.1 m > length).
std::optional<Segment> sample_segment(const ClothoidSpline& curve, double s_begin);

/// The segment ending at the last pose of a travelled track (odometry, oldest first, any
/// spacing): the track's last 1.1 m, resampled every 0.1 m of travelled distance by linear
/// interpolation of position and heading; κ_i = Δθ/Δs between neighbouring samples (one-sided
/// at the ends). nullopt while the track is shorter than 1.1 m.
std::optional<Segment> segment_from_track(const std::vector<Pose2>& track);

/// Net1 + Net2 as the controller sees them: softmax probabilities in Maneuver order.
/// Implementations are thread-compatible (const calls from one thread at a time).
class ManeuverClassifier {
 public:
  virtual ~ManeuverClassifier() = default;
  virtual std::array<double, kManeuverCount> classify(const SegmentFeatures& features) const = 0;
};

/// One trajectory's passage through a cell: its class there and its mean heading (rad).
struct BehaviourEntry {
  Maneuver maneuver = Maneuver::kStraight;
  double heading = 0.0;
};

/// The behavioural map: square cells (1 m by default) in the map frame, axis-aligned,
/// cell (ix, iy) covering [origin.x + ix·size, +size) × [origin.y + iy·size, +size).
struct BehaviourGrid {
  Point2 origin;
  double cell_size = 1.0;
  int width = 0, height = 0;
  std::vector<std::vector<BehaviourEntry>> cells;  ///< row-major, iy * width + ix

  /// The entries of the cell containing p; nullptr outside the grid.
  const std::vector<BehaviourEntry>* at(Point2 p) const;
};

}  // namespace harc::walker_arbitration
