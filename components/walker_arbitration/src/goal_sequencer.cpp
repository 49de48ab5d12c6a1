#include "harc/walker_arbitration/goal_sequencer.hpp"

#include <harc/base/check.hpp>

#include <cmath>

namespace harc::walker_arbitration {

GoalSequencer::GoalSequencer(GoalSequencerConfig config) : config_(std::move(config)) {
  HARC_THROW_UNLESS(!config_.goals.empty(), "goal sequencer: no goals");
  for (const Pose2& g : config_.goals)
    HARC_THROW_UNLESS(std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.theta),
                      "goal sequencer: a goal is not finite");
  HARC_THROW_UNLESS(config_.reach_radius > 0 && config_.dwell_s >= 0,
                    "goal sequencer: reach_radius must be > 0 and dwell_s >= 0");
}

std::optional<Pose2> GoalSequencer::update(const Pose2& pose, Time now) {
  if (!started_) {
    started_ = true;
    return config_.goals[index_];
  }
  const Pose2& goal = config_.goals[index_];
  if (!(std::hypot(pose.x - goal.x, pose.y - goal.y) <= config_.reach_radius)) {
    inside_since_.reset();
    return std::nullopt;
  }
  if (!inside_since_) inside_since_ = now;
  if (to_seconds(now - *inside_since_) < config_.dwell_s) return std::nullopt;
  inside_since_.reset();
  ++reached_;
  index_ = (index_ + 1) % config_.goals.size();
  return config_.goals[index_];
}

}  // namespace harc::walker_arbitration
