#pragma once
// Gesture segmentation on hand speed (thesis §5.3.1, Fig. 5.2): gesture transitions are where
// the hands' velocity changes abruptly — in practice the near-stops between reach, transport
// and return. The speed of the faster hand (wrists), smoothed, is cut at its local minima that
// lie below `pause_speed` or below `dip_ratio` × the peaks on both sides; with hysteresis:
// after a boundary the next one needs the speed to exceed `rearm_speed` first.
#include <vector>

#include "harc/skeleton/skeleton.hpp"

namespace harc::skeleton {

struct SegmentationConfig {
  double smoothing_s = 0.1;   ///< moving-average window of the speed, s
  double pause_speed = 0.08;  ///< m/s: a minimum below this is a boundary
  /// m/s: after a boundary no other is made until the speed has exceeded this (hysteresis:
  /// a jittering hand in a pause, below rearm_speed, gives one boundary, not one per wobble)
  double rearm_speed = 0.15;
  double dip_ratio =
      0.35;  ///< a minimum below this fraction of both neighbouring peaks is a boundary
  double min_segment_s = 0.3;  ///< boundaries closer than this are merged (the slower minimum wins)
};

struct Segment {
  int begin = 0;  ///< first frame
  int end = 0;    ///< one past the last frame
};

/// Hand speed per frame (m/s): max of the two wrists' central-difference speeds, smoothed.
std::vector<double> hand_speed(const std::vector<Pose>& poses, double fps, double smoothing_s);

/// @return segments covering [0, poses.size()) in order, without gaps.
/// @throws SkeletonError for fps ≤ 0 or non-finite poses.
std::vector<Segment> segment_by_hand_speed(const std::vector<Pose>& poses, double fps,
                                           const SegmentationConfig& cfg = {});

}  // namespace harc::skeleton
