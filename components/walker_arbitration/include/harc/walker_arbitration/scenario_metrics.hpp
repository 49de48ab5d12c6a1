#pragma once
// The outcome of one walker_scenario run (issue 13 item 8), accumulated from samples of the
// simulator's truth and the arbitration's state at a fixed period. Plain values, time passed in.
//   intervention_fraction = share of samples with max(|τ_r|, |τ_l|) > torque_threshold_nm
//   mean_abs_torque_nm    = mean over samples of (|τ_r| + |τ_l|) / 2 (the drives' torque)
//   drive_stops           = times the drives went from enabled to off (the bridge's watchdog
//                           or a lost heartbeat); unguided_s = time with them off
#include <cstdint>
#include <string>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

struct ScenarioSample {
  double t = 0.0;                                ///< s since the goal was given
  Pose2 pose;                                    ///< truth
  double torque_right = 0.0, torque_left = 0.0;  ///< N·m the drives applied
  double lambda = 0.0;                           ///< the arbitration's authority
  double clearance = 0.0;                        ///< m, footprint to the nearest wall
  double path_length = 0.0;                      ///< m since the start (truth)
  std::uint32_t collisions = 0;                  ///< contact episodes since the start
  bool inside_dangerous = false;
  bool drives_enabled = true;
};

struct ScenarioResult {
  bool reached = false;
  double time_s = 0.0;
  std::uint32_t collisions = 0;
  double min_clearance_m = 0.0;
  double intervention_fraction = 0.0;
  double mean_abs_torque_nm = 0.0;
  std::uint64_t disengagements = 0;
  std::uint64_t disengagements_in_danger = 0;
  double path_length_m = 0.0;
  std::uint64_t drive_stops = 0;
  double unguided_s = 0.0;
};

class ScenarioMetrics {
 public:
  explicit ScenarioMetrics(double torque_threshold_nm = 0.05);
  void add(const ScenarioSample& s);
  /// A disengagement began; `inside_dangerous` is the walker's state then.
  void add_disengagement(bool inside_dangerous);
  ScenarioResult result(bool reached) const;
  const std::vector<ScenarioSample>& samples() const { return samples_; }

 private:
  double threshold_;
  std::vector<ScenarioSample> samples_;
  std::uint64_t disengagements_ = 0, in_danger_ = 0;
};

/// The result as one JSON object with the key names (then drive_stops, unguided_s).
std::string to_json(const ScenarioResult& r);

}  // namespace harc::walker_arbitration
