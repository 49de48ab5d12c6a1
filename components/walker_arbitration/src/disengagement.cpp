#include "harc/walker_arbitration/disengagement.hpp"

#include <cmath>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {

DisengagementMonitor::DisengagementMonitor(const DisengagementConfig& c) : config_(c) {
  HARC_THROW_UNLESS(c.heading_threshold > 0 && c.power_threshold > 0 && c.min_speed >= 0 &&
                        c.hold_s >= 0 && c.disengage_s >= 0 && std::isfinite(c.hold_s) &&
                        std::isfinite(c.disengage_s) && std::isfinite(c.heading_threshold) &&
                        std::isfinite(c.power_threshold),
                    c.heading_threshold, c.power_threshold, c.min_speed, c.hold_s, c.disengage_s);
}

void DisengagementMonitor::reset() { opposing_ = disengaged_ = suppressed_this_episode_ = false; }

bool DisengagementMonitor::update(const OppositionSample& s, Time now) {
  if (disengaged_) {
    if (s.in_danger || now >= disengaged_until_) {
      disengaged_ = false;
      opposing_ = false;  // the opposition timer starts again from zero
      suppressed_this_episode_ = false;
    }
    return !disengaged_;
  }
  // A NaN compares false everywhere: it never counts as opposition.
  const bool moving = std::fabs(s.speed) >= config_.min_speed;
  const bool against = std::fabs(s.heading_error) >= config_.heading_threshold ||
                       s.opposing_power >= config_.power_threshold;
  if (!(moving && against)) {
    opposing_ = false;
    suppressed_this_episode_ = false;
    return true;
  }
  if (!opposing_) {
    opposing_ = true;
    opposition_since_ = now;
  }
  if (std::chrono::duration<double>(now - opposition_since_).count() < config_.hold_s) return true;
  if (s.in_danger) {
    if (!suppressed_this_episode_) ++suppressed_;
    suppressed_this_episode_ = true;
    return true;
  }
  disengaged_ = true;
  disengaged_until_ = now + std::chrono::duration_cast<Duration>(
                                std::chrono::duration<double>(config_.disengage_s));
  ++disengagements_;
  return false;
}

}  // namespace harc::walker_arbitration
