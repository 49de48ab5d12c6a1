#pragma once
// Online forecasting session for one person (the component's DDS-free core): validates each
// incoming frame, keeps the gap-filled 12-frame history, handles duplicated, out-of-order and
// late stamps and a lost person, and forecasts once the history is full.
//   - duplicate stamp (|Δt| < 1 ms) or older than the last accepted: dropped (status says which)
//   - gap ≤ max_interpolated_frames missing frames: the missing frames are interpolated
//   - longer gap, or person not tracked: history reset (forecasting resumes after 12 frames)
//   - wrong joint count, tracking value outside 0..2, or a non-finite position on a joint
//     reported as tracked/inferred: rejected (nothing forecast), the history is kept
#include <harc/base/time.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "harc/skeleton/forecaster.hpp"

namespace harc::skeleton {

struct OnlineConfig {
  double fps = 30.0;
  int max_interpolated_frames = 3;
};

enum class OnlineStatus {
  kForecast,
  kWarmingUp,
  kDuplicate,
  kOutOfOrder,
  kRejected,
  kPersonLost,
  kGapReset
};
const char* to_string(OnlineStatus s);

/// One incoming skeleton: joint_count positions (m) and tracking values as received. Plain
/// arrays, not Eigen, so that DDS-facing code instantiates no Eigen expression (see
/// skeleton_msg.hpp).
struct RawSkeleton {
  Time stamp;  ///< on the sender's clock
  bool person_tracked = true;
  std::vector<std::array<double, 3>> positions;
  std::vector<int> tracking;
};

class OnlineForecaster {
 public:
  /// @param method not owned; must outlive this object
  OnlineForecaster(const Forecaster& method, OnlineConfig cfg = {});

  /// Feeds one frame. @return the status; *out holds the forecast when kForecast, *why the
  /// reason when kRejected.
  OnlineStatus push(const RawSkeleton& s, Forecast* out, std::string* why = nullptr);
  void reset();
  int history_size() const { return static_cast<int>(history_.size()); }

 private:
  void append(const Pose& p);
  const Forecaster& method_;
  OnlineConfig cfg_;
  GapFiller filler_;
  std::vector<Pose> history_;  // oldest first, at most kObserved
  std::optional<Time> last_stamp_;
};

}  // namespace harc::skeleton
