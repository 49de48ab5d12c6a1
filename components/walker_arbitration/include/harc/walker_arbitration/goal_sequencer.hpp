#pragma once
// A loop of goals for the simulated deployment (deploy/sim.yaml): the walker is sent to
// goals[0], and once its pose has stayed within `reach_radius` of the current goal for
// `dwell_s`, to the next, wrapping around. Time is passed in; nothing here knows DDS.
#include <harc/base/time.hpp>

#include <cstddef>
#include <optional>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

struct GoalSequencerConfig {
  std::vector<Pose2> goals;   ///< at least one, finite
  double reach_radius = 0.5;  ///< m
  double dwell_s = 3.0;       ///< s at the goal before the next
};

class GoalSequencer {
 public:
  /// @throws InvalidArgument for no goals, a non-finite goal, radius ≤ 0 or dwell < 0.
  explicit GoalSequencer(GoalSequencerConfig config);

  /// The goal to publish now: the first one on the first call, the next one when the
  /// current goal has been held long enough, nullopt when nothing changes.
  std::optional<Pose2> update(const Pose2& pose, Time now);
  std::size_t index() const { return index_; }
  std::size_t reached() const { return reached_; }

 private:
  GoalSequencerConfig config_;
  std::size_t index_ = 0;
  std::size_t reached_ = 0;
  bool started_ = false;
  std::optional<Time> inside_since_;
};

}  // namespace harc::walker_arbitration
