#include "harc/walker_arbitration/scenario_metrics.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace harc::walker_arbitration {

ScenarioMetrics::ScenarioMetrics(double torque_threshold_nm) : threshold_(torque_threshold_nm) {
  HARC_THROW_UNLESS(torque_threshold_nm >= 0.0);
}

void ScenarioMetrics::add(const ScenarioSample& s) { samples_.push_back(s); }

void ScenarioMetrics::add_disengagement(bool inside_dangerous) {
  ++disengagements_;
  if (inside_dangerous) ++in_danger_;
}

ScenarioResult ScenarioMetrics::result(bool reached) const {
  ScenarioResult r;
  r.reached = reached;
  r.disengagements = disengagements_;
  r.disengagements_in_danger = in_danger_;
  if (samples_.empty()) return r;
  double sum = 0.0;
  std::size_t intervening = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  for (const auto& s : samples_) {
    const double ar = std::abs(s.torque_right), al = std::abs(s.torque_left);
    sum += 0.5 * (ar + al);
    if (std::max(ar, al) > threshold_) ++intervening;
    min_clearance = std::min(min_clearance, s.clearance);
  }
  const double n = static_cast<double>(samples_.size());
  r.time_s = samples_.back().t;
  r.collisions = samples_.back().collisions - samples_.front().collisions;
  r.min_clearance_m = min_clearance;
  r.intervention_fraction = static_cast<double>(intervening) / n;
  r.mean_abs_torque_nm = sum / n;
  r.path_length_m = samples_.back().path_length - samples_.front().path_length;
  std::size_t off = 0;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (!samples_[i].drives_enabled) ++off;
    if (i > 0 && samples_[i - 1].drives_enabled && !samples_[i].drives_enabled) ++r.drive_stops;
  }
  if (!samples_.front().drives_enabled) ++r.drive_stops;
  if (samples_.size() > 1)
    r.unguided_s = static_cast<double>(off) * (samples_.back().t - samples_.front().t) /
                   static_cast<double>(samples_.size() - 1);
  return r;
}

std::string to_json(const ScenarioResult& r) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "{\"reached\": %s, \"time_s\": %.3f, \"collisions\": %u, \"min_clearance_m\": %.4f, "
      "\"intervention_fraction\": %.4f, \"mean_abs_torque_nm\": %.5f, "
      "\"disengagements\": %llu, \"disengagements_in_danger\": %llu, "
      "\"path_length_m\": %.3f, \"drive_stops\": %llu, \"unguided_s\": %.2f}",
      r.reached ? "true" : "false", r.time_s, r.collisions, r.min_clearance_m,
      r.intervention_fraction, r.mean_abs_torque_nm,
      static_cast<unsigned long long>(r.disengagements),
      static_cast<unsigned long long>(r.disengagements_in_danger), r.path_length_m,
      static_cast<unsigned long long>(r.drive_stops), r.unguided_s);
  return buf;
}

}  // namespace harc::walker_arbitration
