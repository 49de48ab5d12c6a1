#include "harc/walker_arbitration/disengagement.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>

#include "harc/walker_arbitration/semantic_priors.hpp"

using namespace harc::walker_arbitration;
using harc::Time;

namespace {

Time at(double s) { return Time::from_seconds(s); }
const OppositionSample kOpposing{0.9, 0.0, 0.8, false};
const OppositionSample kFollowing{0.05, 0.0, 0.8, false};

TEST(Disengagement, SustainedOppositionLetsGoForTheConfiguredTime) {
  DisengagementMonitor m;  // hold 1.5 s, off 5 s
  double t = 0;
  for (; t < 1.49; t += 0.01) ASSERT_TRUE(m.update(kOpposing, at(t))) << t;
  for (; t < 1.52; t += 0.01) m.update(kOpposing, at(t));
  EXPECT_FALSE(m.engaged());
  EXPECT_EQ(m.disengagements(), 1u);
  // Off for 5 s whatever the user does, then back.
  for (; t < 6.49; t += 0.01) ASSERT_FALSE(m.update(kFollowing, at(t))) << t;
  for (; t < 6.55; t += 0.01) m.update(kFollowing, at(t));
  EXPECT_TRUE(m.engaged());
  EXPECT_EQ(m.disengagements(), 1u);
}

TEST(Disengagement, ShortOrSlowOppositionDoesNot) {
  DisengagementMonitor m;
  double t = 0;
  for (int round = 0; round < 5; ++round) {
    for (int k = 0; k < 100; ++k, t += 0.01) m.update(kOpposing, at(t));  // 1 s against
    for (int k = 0; k < 10; ++k, t += 0.01) m.update(kFollowing, at(t));  // then along
  }
  OppositionSample standing = kOpposing;
  standing.speed = 0.0;  // turning the walker on the spot is not opposition
  for (int k = 0; k < 300; ++k, t += 0.01) m.update(standing, at(t));
  EXPECT_TRUE(m.engaged());
  EXPECT_EQ(m.disengagements(), 0u);
}

TEST(Disengagement, EffortAgainstTheMotorsCountsToo) {
  DisengagementMonitor m;
  const OppositionSample pushing{0.1, 0.8, 0.8, false};  // heading fine, 0.8 W against
  double t = 0;
  for (; t < 1.6; t += 0.01) m.update(pushing, at(t));
  EXPECT_FALSE(m.engaged());
}

TEST(Disengagement, NeverInsideADangerousCell) {
  DisengagementMonitor m;
  OppositionSample danger = kOpposing;
  danger.in_danger = true;
  double t = 0;
  for (; t < 10.0; t += 0.01) ASSERT_TRUE(m.update(danger, at(t))) << t;
  EXPECT_EQ(m.disengagements(), 0u);
  EXPECT_EQ(m.suppressed_in_danger(), 1u);  // one sustained episode, counted once
  // Out of the dangerous cells, still opposing: it lets go at once (held long enough).
  m.update(kOpposing, at(t));
  EXPECT_FALSE(m.engaged());
  EXPECT_EQ(m.disengagements(), 1u);
}

TEST(Disengagement, EnteringADangerousCellReengagesAtOnce) {
  DisengagementMonitor m;
  double t = 0;
  for (; t < 1.6; t += 0.01) m.update(kOpposing, at(t));
  ASSERT_FALSE(m.engaged());
  OppositionSample danger = kOpposing;
  danger.in_danger = true;
  EXPECT_TRUE(m.update(danger, at(t + 0.01)));
  // And the hold starts again from zero: another 1.5 s outside before it lets go.
  t += 0.02;
  const double restart = t;
  while (m.update(kOpposing, at(t))) t += 0.01;
  EXPECT_NEAR(t - restart, 1.5, 0.02);
}

TEST(Disengagement, BadConfigThrows) {
  DisengagementConfig c;
  c.hold_s = -1;
  EXPECT_THROW(DisengagementMonitor{c}, harc::InvalidArgument);
}

TEST(SemanticPriors, StopProbabilityLowersTheReferenceSpeedAndStairsAreFlagged) {
  SemanticPriors p;
  p.origin = {0, 0};
  p.cell_size = 1.0;
  p.width = 2;
  p.height = 1;
  p.stop_probability = {0.5f, 2.0f};
  p.stairs = {0, 1};
  ASSERT_TRUE(p.valid());
  const PriorConfig c;  // slope 0.8, floor 0.2
  EXPECT_NEAR(reference_speed_factor(p, {0.5, 0.5}, c), 1.0 - 0.8 * 0.5, 1e-6);
  EXPECT_NEAR(reference_speed_factor(p, {1.5, 0.5}, c), 0.2, 1e-12);  // 2 read as 1, floored
  EXPECT_DOUBLE_EQ(reference_speed_factor(p, {5, 5}, c), 1.0);        // outside: no effect
  EXPECT_FALSE(p.stairs_at({0.5, 0.5}));
  EXPECT_TRUE(p.stairs_at({1.5, 0.5}));
  p.stairs = {1};  // one value for two cells
  EXPECT_FALSE(p.valid());
}

}  // namespace
