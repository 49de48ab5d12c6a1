#pragma once
// Forecasting windows over recorded sequences: N = 12 observed frames, then T = 60 future
// frames (thesis §5.3.3). Observed frames are gap-filled causally (a joint that is not tracked
// keeps its last tracked position, as the component does online); future frames are scored
// only where the sensor tracked the joint.
#include <array>
#include <vector>

#include "harc/skeleton/skeleton.hpp"

namespace harc::skeleton {

inline constexpr int kObserved = 12;  ///< frames in (0.4 s at 30 fps)
inline constexpr int kHorizon = 60;   ///< frames out (2 s at 30 fps)

/// Causal gap filler: feed frames in order, get a complete pose per frame.
class GapFiller {
 public:
  /// Writes into *filled the pose with every not-tracked or non-finite joint replaced by its
  /// last good value; a joint never seen yet takes its nearest seen ancestor's position (or
  /// the mean of the good joints). @return false, leaving *filled alone, when the frame has
  /// no usable joint at all (person lost).
  bool push(const Frame& f, Pose* filled);
  void reset() {
    have_ = {};
    any_ = false;
  }

 private:
  Pose last_ = Pose::Zero();
  std::array<bool, kJoints> have_{};
  bool any_ = false;
};

struct WindowRef {
  int seq = 0;    ///< index into Dataset::sequences
  int start = 0;  ///< first observed frame
};

struct Dataset {
  std::vector<Sequence> sequences;
  std::vector<std::vector<Pose>> filled;                      ///< per sequence, per frame
  std::vector<std::vector<std::array<bool, kJoints>>> valid;  ///< tracked and finite
  std::vector<WindowRef> windows;

  /// First observed frame of window w (kObserved consecutive filled poses).
  const Pose* history(const WindowRef& w) const {
    return &filled[static_cast<std::size_t>(w.seq)][static_cast<std::size_t>(w.start)];
  }
  const Frame& future_frame(const WindowRef& w, int k) const {
    return sequences[static_cast<std::size_t>(w.seq)]
        .frames[static_cast<std::size_t>(w.start + kObserved + k)];
  }
  const std::array<bool, kJoints>& future_valid(const WindowRef& w, int k) const {
    return valid[static_cast<std::size_t>(w.seq)]
                [static_cast<std::size_t>(w.start + kObserved + k)];
  }
};

/// Builds windows every `stride` frames. A window is kept when all observed frames have the
/// person (no lost frame) and at least `min_future_valid` of its future joint samples are
/// tracked. Sequences must be 30 fps-like: time steps within 1.5/fps.
/// @throws SkeletonError for stride < 1 or a sequence whose fps differs from 30 by > 10 %.
Dataset make_dataset(std::vector<Sequence> sequences, int stride, double min_future_valid = 0.8);

}  // namespace harc::skeleton
