#pragma once
// The opposition exception (thesis §4.5): when the user keeps steering against the guidance,
// guidance lets go for a while — except where letting go is dangerous (stairs).
//
// Opposition, per step: moving (|v| ≥ min_speed) with the walker's heading away from the
// guidance's, |wrap(θ* − θ)| ≥ heading_threshold, or with the user's effort against the
// command: the mean over both casters of −τ_cmd,i · α̇_i (power the user puts in against the
// motors) ≥ power_threshold.
// State machine (time passed in):
//   engaged:     opposition held for hold_s → disengaged until now + disengage_s (counted),
//                unless the walker is in a dangerous cell: then it stays engaged and the
//                suppression is counted (once per sustained episode);
//   disengaged:  guidance off; back to engaged when the time is up, or at once on entering a
//                dangerous cell (guidance is never off inside one); the opposition timer
//                restarts from zero.

#include <cstdint>

#include <harc/base/time.hpp>

namespace harc::walker_arbitration {

struct DisengagementConfig {
  double heading_threshold = 0.6;  ///< rad
  double power_threshold = 0.5;    ///< W, user against the motors
  double min_speed = 0.1;          ///< m/s
  double hold_s = 1.5;
  double disengage_s = 5.0;
};

struct OppositionSample {
  double heading_error = 0.0;   ///< wrap(θ* − θ), rad
  double opposing_power = 0.0;  ///< mean of −τ_cmd,i α̇_i, W
  double speed = 0.0;           ///< m/s
  bool in_danger = false;       ///< the walker's cell is dangerous (map layer or stairs prior)
};

class DisengagementMonitor {
 public:
  /// @throws InvalidArgument for a threshold or time that is negative or not finite.
  explicit DisengagementMonitor(const DisengagementConfig& config = {});

  /// One step; returns whether guidance is engaged now.
  bool update(const OppositionSample& sample, Time now);
  bool engaged() const { return !disengaged_; }
  bool opposing() const { return opposing_; }
  std::uint64_t disengagements() const { return disengagements_; }
  /// Times sustained opposition would have disengaged but the walker was in a dangerous cell.
  std::uint64_t suppressed_in_danger() const { return suppressed_; }
  void reset();

 private:
  DisengagementConfig config_;
  bool opposing_ = false;
  bool disengaged_ = false;
  bool suppressed_this_episode_ = false;
  Time opposition_since_;
  Time disengaged_until_;
  std::uint64_t disengagements_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace harc::walker_arbitration
