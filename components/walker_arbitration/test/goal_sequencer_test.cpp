#include "harc/walker_arbitration/goal_sequencer.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace harc::walker_arbitration {
namespace {

Time at(double s) { return Time::from_seconds(s); }

TEST(GoalSequencer, LoopsThroughTheGoalsAfterADwellAtEach) {
  GoalSequencer seq({{{1, 0, 0}, {5, 0, 0}}, 0.5, 2.0});
  auto g = seq.update({0, 0, 0}, at(0));
  ASSERT_TRUE(g);
  EXPECT_DOUBLE_EQ(g->x, 1.0);
  EXPECT_FALSE(seq.update({0, 0, 0}, at(1)));    // not there yet
  EXPECT_FALSE(seq.update({0.8, 0, 0}, at(2)));  // there, dwell starts
  EXPECT_FALSE(seq.update({0.8, 0, 0}, at(3.9)));
  g = seq.update({0.8, 0, 0}, at(4.0));
  ASSERT_TRUE(g);
  EXPECT_DOUBLE_EQ(g->x, 5.0);
  EXPECT_EQ(seq.reached(), 1U);
  // Leaving the radius restarts the dwell.
  EXPECT_FALSE(seq.update({5, 0.2, 0}, at(10)));
  EXPECT_FALSE(seq.update({3, 0, 0}, at(11)));
  EXPECT_FALSE(seq.update({5, 0, 0}, at(12)));
  EXPECT_FALSE(seq.update({5, 0, 0}, at(13.5)));
  g = seq.update({5, 0, 0}, at(14));
  ASSERT_TRUE(g);
  EXPECT_DOUBLE_EQ(g->x, 1.0) << "wraps around";
  EXPECT_EQ(seq.index(), 0U);
}

TEST(GoalSequencer, RefusesABadConfig) {
  EXPECT_THROW(GoalSequencer({{}, 0.5, 1.0}), InvalidArgument);
  EXPECT_THROW(GoalSequencer({{{NAN, 0, 0}}, 0.5, 1.0}), InvalidArgument);
  EXPECT_THROW(GoalSequencer({{{1, 0, 0}}, 0.0, 1.0}), InvalidArgument);
  EXPECT_THROW(GoalSequencer({{{1, 0, 0}}, 0.5, -1.0}), InvalidArgument);
}

}  // namespace
}  // namespace harc::walker_arbitration
