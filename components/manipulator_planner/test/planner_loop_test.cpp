// The control loop: it completes the cell's task loop without a person; stale joint states
// stop the setpoints and it resumes from the actual position; a stale skeleton grows the
// last seen pose; a new skeleton in the way makes rrt_current halt and re-plan.
#include "harc/manipulator_planner/planner_loop.hpp"

#include "harc/manipulator_planner/baseline_planners.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mp = harc::manipulator_planner;
using harc::Time;

namespace {

const std::string kCellDir = HARC_CELL_DIR;

const mp::Cell& cell() {
  static const mp::Cell c = mp::load_cell(kCellDir + "/thesis_cell.yaml");
  return c;
}

/// A person standing still with the right hand at `hand` (every other joint 0.6 m behind).
mp::ObservedSkeleton person_with_hand_at(const Eigen::Vector3d& hand) {
  mp::ObservedSkeleton s;
  for (int j = 0; j < harc::skeleton::kJoints; ++j) {
    s.position.row(j) = Eigen::Vector3d(hand.x(), hand.y() - 0.6, 1.2).transpose();
    s.tracking[static_cast<std::size_t>(j)] = harc::skeleton::Tracking::kTracked;
  }
  for (int j : {harc::skeleton::kHandR, harc::skeleton::kHandTipR, harc::skeleton::kWristR,
                harc::skeleton::kThumbR})
    s.position.row(j) = hand.transpose();
  s.position.row(harc::skeleton::kElbowR) = (hand + Eigen::Vector3d(0, -0.3, 0)).transpose();
  return s;
}

TEST(PlannerLoop, CompletesTheTaskLoopWithoutAPerson) {
  const mp::CollisionChecker checker(cell());
  mp::StopAndGoPlanner planner(cell(), checker);
  mp::PlannerLoop loop(cell(), checker, planner, {}, {});
  const double dt = 0.01;
  Time now = Time::from_seconds(10);
  mp::Joints q = cell().home;
  mp::LoopOutput out;
  int plans_adopted = 0;
  for (int i = 0; i < 6000 && out.status.legs_completed < 4; ++i) {
    loop.on_joint_state(now, q);
    out = loop.step(now, dt);
    ASSERT_TRUE(out.setpoint);
    q = *out.setpoint;  // a perfect arm
    plans_adopted += out.new_plan ? 1 : 0;
    now += harc::from_seconds(dt);
  }
  EXPECT_EQ(out.status.legs_completed, 4);
  EXPECT_GE(plans_adopted, 4);
  EXPECT_EQ(out.status.mode, mp::PlannerMode::kReactive);
  EXPECT_EQ(out.status.plan_failures, 0);
  EXPECT_EQ(loop.executor_counters().protective_stops, 0);
}

TEST(PlannerLoop, StaleJointStatesStopCommandingAndItResumesFromTheArm) {
  const mp::CollisionChecker checker(cell());
  mp::StopAndGoPlanner planner(cell(), checker);
  mp::PlannerLoop loop(cell(), checker, planner, {}, {});
  Time now = Time::from_seconds(1);
  EXPECT_FALSE(loop.step(now, 0.01).setpoint) << "no joint state yet";
  loop.on_joint_state(now, cell().home);
  mp::Joints q = cell().home;
  for (int i = 0; i < 50; ++i) {
    loop.on_joint_state(now, q);
    const auto out = loop.step(now, 0.01);
    ASSERT_TRUE(out.setpoint);
    q = *out.setpoint;
    now += harc::from_seconds(0.01);
  }
  // Joint states stop: after the 0.1 s timeout, no more setpoints and mode stopped.
  const Time last = now;
  now += harc::from_seconds(0.15);
  const auto stale = loop.step(now, 0.01);
  EXPECT_FALSE(stale.setpoint);
  EXPECT_EQ(stale.status.mode, mp::PlannerMode::kStopped);
  (void)last;
  // The arm was moved meanwhile: the loop resumes from where it is, not from its setpoint.
  mp::Joints moved = q;
  moved[0] += 0.05;
  loop.on_joint_state(now, moved);
  const auto resumed = loop.step(now, 0.01);
  ASSERT_TRUE(resumed.setpoint);
  EXPECT_LT(std::abs((*resumed.setpoint)[0] - moved[0]), 0.01);
}

TEST(PlannerLoop, AStaleSkeletonGrowsTheLastSeenPose) {
  const mp::CollisionChecker checker(cell());
  mp::StopAndGoPlanner planner(cell(), checker);
  mp::PlannerLoop loop(cell(), checker, planner, {}, {});
  Time now = Time::from_seconds(1);
  loop.on_joint_state(now, cell().home);
  loop.on_skeleton(now, person_with_hand_at({0.0, -0.3, 1.0}), true);
  const auto fresh = loop.step(now, 0.01);
  ASSERT_GT(fresh.status.separation_m, 0.9);
  now += harc::from_seconds(0.7);  // 0.5 s past the 0.2 s timeout: 0.8 m more at 1.6 m/s
  loop.on_joint_state(now, *fresh.setpoint);
  const auto stale = loop.step(now, 0.01);
  EXPECT_NEAR(fresh.status.separation_m - stale.status.separation_m, 0.8, 0.05);
  EXPECT_LT(stale.status.ssm_scale, 1.0);
}

TEST(PlannerLoop, RrtCurrentHaltsAndReplansWhenTheSkeletonBlocksThePlan) {
  const mp::CollisionChecker checker(cell());
  mp::RrtCurrentPlanner planner(cell(), checker);
  mp::PlannerTraits traits;
  traits.replans_on_human = true;
  mp::PlannerLoopConfig config;
  config.plan_budget = std::chrono::duration<double>(0.5);
  mp::PlannerLoop loop(cell(), checker, planner, traits, config);
  const double dt = 0.01;
  Time now = Time::from_seconds(1);
  mp::Joints q = cell().home;
  // Drive to the first leg's goal (the tray), then the second leg starts towards the output.
  mp::LoopOutput out;
  for (int i = 0; i < 3000 && out.status.legs_completed < 1; ++i) {
    loop.on_joint_state(now, q);
    out = loop.step(now, dt);
    q = *out.setpoint;
    now += harc::from_seconds(dt);
  }
  ASSERT_EQ(out.status.legs_completed, 1);
  for (int i = 0; i < 80; ++i) {  // 0.8 s into the next leg (dwell 0.3 s, then moving)
    loop.on_joint_state(now, q);
    out = loop.step(now, dt);
    q = *out.setpoint;
    now += harc::from_seconds(dt);
  }
  // A forearm appears across the rest of the straight path, 0.9 m away from the arm.
  const auto& legs = mp::default_task_loop(cell());
  const Eigen::Vector3d goal_tcp = cell().arm.tcp_in_world(legs[1].goal).translation();
  const Eigen::Vector3d here = cell().arm.tcp_in_world(q).translation();
  const Eigen::Vector3d block = here + 0.6 * (goal_tcp - here);
  const int plans_before = static_cast<int>(out.status.plans);
  for (int i = 0; i < 1000 && out.status.legs_completed < 2; ++i) {
    loop.on_skeleton(now, person_with_hand_at(block), true);
    loop.on_joint_state(now, q);
    out = loop.step(now, dt);
    q = *out.setpoint;
    now += harc::from_seconds(dt);
  }
  EXPECT_GE(out.status.replan_halts, 1);
  EXPECT_GT(out.status.plans, plans_before);
  EXPECT_GT(out.status.separation_m, 0.0);
}

}  // namespace
