#include "harc/walker_arbitration/scenario_metrics.hpp"

#include <gtest/gtest.h>

namespace harc::walker_arbitration {
namespace {

ScenarioSample sample(double t, double tr, double tl, double clearance, double length,
                      std::uint32_t collisions) {
  ScenarioSample s;
  s.t = t;
  s.torque_right = tr;
  s.torque_left = tl;
  s.clearance = clearance;
  s.path_length = length;
  s.collisions = collisions;
  return s;
}

TEST(ScenarioMetrics, HandComputedRun) {
  ScenarioMetrics m(0.05);
  m.add(sample(0.0, 0.0, 0.0, 0.5, 1.0, 2));
  m.add(sample(0.1, 0.2, -0.1, 0.3, 1.1, 2));    // intervening, |τ| mean 0.15
  m.add(sample(0.2, 0.01, 0.03, 0.4, 1.2, 3));   // below the threshold, mean 0.02
  m.add(sample(0.3, -0.06, 0.0, 0.35, 1.5, 3));  // intervening, mean 0.03
  m.add_disengagement(false);
  m.add_disengagement(true);
  const ScenarioResult r = m.result(true);
  EXPECT_TRUE(r.reached);
  EXPECT_DOUBLE_EQ(r.time_s, 0.3);
  EXPECT_EQ(r.collisions, 1U) << "episodes during the run only";
  EXPECT_DOUBLE_EQ(r.min_clearance_m, 0.3);
  EXPECT_DOUBLE_EQ(r.intervention_fraction, 0.5);
  EXPECT_NEAR(r.mean_abs_torque_nm, (0.15 + 0.02 + 0.03) / 4, 1e-12);
  EXPECT_NEAR(r.path_length_m, 0.5, 1e-12);
  EXPECT_EQ(r.disengagements, 2U);
  EXPECT_EQ(r.disengagements_in_danger, 1U);
  const std::string j = to_json(r);
  for (const char* key : {"\"reached\": true", "\"time_s\"", "\"collisions\": 1",
                          "\"min_clearance_m\"", "\"intervention_fraction\": 0.5000",
                          "\"mean_abs_torque_nm\"", "\"disengagements\": 2", "\"path_length_m\""})
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
}

TEST(ScenarioMetrics, NoSamplesIsNotReachedAndZero) {
  const ScenarioResult r = ScenarioMetrics().result(false);
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.collisions, 0U);
  EXPECT_DOUBLE_EQ(r.mean_abs_torque_nm, 0.0);
}

}  // namespace
}  // namespace harc::walker_arbitration
