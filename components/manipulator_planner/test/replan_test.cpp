// The replanning policy: a newer forecast, a plan whose remaining part meets the new
// prediction, no plan; and the replanned path is certified against the new prediction.
#include "planner_fixture.hpp"

#include "harc/manipulator_planner/motion_bound.hpp"
#include "harc/manipulator_planner/replan_policy.hpp"
#include "harc/manipulator_planner/sipp_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

TEST(ReplanPolicy, NewForecastUnsafeRemainderAndNoPlan) {
  mp::SippOptions o;
  o.timeline.beyond_horizon = mp::BeyondHorizon::kFree;
  mp::SippPlanner planner(cell(), small_roadmap(), o);
  const mp::CollisionChecker checker(cell());
  const mp::Joints lever = mp::lever_arms(cell().arm);
  mp::PlanRequest req;
  req.start = location("robot_tray");
  req.goal = location("shared_fixture");
  req.now = harc::Time::from_seconds(100.0);
  req.budget = std::chrono::seconds(5);
  const mp::PlanResult plan = planner.plan(req);
  ASSERT_EQ(plan.status, mp::PlanStatus::kSolved) << plan.message;
  const mp::PlanInUse in_use{&plan.trajectory, req.goal, harc::Time::from_seconds(99.9)};

  // 0.3 s into the plan, a forecast stamped then puts a hand, for 0.1 s, where the arm
  // would be near the end of its plan.
  const harc::Time now = req.now + harc::from_seconds(0.3);
  ASSERT_GT(plan.trajectory.duration(), 1.0);
  const int k_meet = static_cast<int>(std::floor((0.8 * plan.trajectory.duration() - 0.3) / 0.1));
  const double meet = 0.3 + (k_meet + 0.5) * 0.1;
  const Eigen::Vector3d there = tcp(plan.trajectory.at(meet).q);
  mp::HumanOccupancy occ = occupancy(40, 0.1, [&](int k) {
    return std::vector<mp::Capsule>{sphere(k == k_meet ? there : kFar, 0.06)};
  });
  occ.stamp = now;
  const mp::HumanTimeline timeline(checker, cell().arm, &occ, now, o.timeline);
  const mp::ReplanDecision unsafe = mp::decide_replan(in_use, now, occ.stamp, &timeline, lever);
  ASSERT_EQ(unsafe.reason, mp::ReplanReason::kPlanUnsafe);
  EXPECT_LE(unsafe.unsafe_at, req.now + harc::from_seconds(meet));
  EXPECT_GE(unsafe.unsafe_at, now);

  // Replanned from where the arm is, against the new prediction: certified safe.
  mp::PlanRequest again = req;
  again.start = plan.trajectory.at(0.3).q;
  again.now = now;
  again.human = &occ;
  const mp::PlanResult replanned = planner.plan(again);
  ASSERT_EQ(replanned.status, mp::PlanStatus::kSolved) << replanned.message;
  EXPECT_TRUE(mp::check_remaining(replanned.trajectory, now, 0.5, timeline, lever).safe);
  EXPECT_GE(replanned.min_predicted_separation_m, o.timeline.safety_margin_m);

  // The hand far away: only the newer stamp asks for a replan; the same stamp does not.
  const mp::HumanOccupancy away =
      occupancy(20, 0.1, [&](int) { return std::vector<mp::Capsule>{sphere(kFar, 0.06)}; });
  mp::HumanOccupancy away_now = away;
  away_now.stamp = now;
  const mp::HumanTimeline far_timeline(checker, cell().arm, &away_now, now, o.timeline);
  EXPECT_EQ(mp::decide_replan(in_use, now, now, &far_timeline, lever).reason,
            mp::ReplanReason::kNewForecast);
  EXPECT_EQ(mp::decide_replan(in_use, now, in_use.forecast_stamp, &far_timeline, lever).reason,
            mp::ReplanReason::kNone);
  EXPECT_EQ(mp::decide_replan({}, now, now, &far_timeline, lever).reason,
            mp::ReplanReason::kNoPlan);
}
