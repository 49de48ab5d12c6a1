// The control loop: it completes the cell's task loop without a person; stale joint states
// stop the setpoints and it resumes from the actual position; a stale skeleton grows the
// last seen pose; a new skeleton in the way makes rrt_current halt and re-plan; a forecast
// that makes a forecast planner's plan unsafe is answered by a re-plan spliced at the next
// rest knot, with the velocity continuous and no halt.
#include "harc/manipulator_planner/planner_loop.hpp"

#include "harc/manipulator_planner/baseline_planners.hpp"
#include "harc/manipulator_planner/time_parameterization.hpp"

#include "planner_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

namespace mp = harc::manipulator_planner;
using harc::Time;

namespace {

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

/// A planner that answers with rest-to-rest motions through fixed waypoints: the first
/// call start → via → goal, later calls start → retreat (a scripted planner does not check
/// the cell: the loop's re-planning is under test, not a planner). Records every request.
class ScriptedPlanner : public mp::MotionPlanner {
 public:
  ScriptedPlanner(mp::Joints via, mp::Joints retreat) : via_(via), retreat_(retreat) {}
  const char* name() const override { return "scripted"; }
  mp::PlanResult plan(const mp::PlanRequest& r) override {
    requests.push_back(r);
    mp::PlanResult out;
    out.status = mp::PlanStatus::kSolved;
    const std::vector<mp::Joints> path = requests.size() == 1
                                             ? std::vector<mp::Joints>{r.start, via_, r.goal}
                                             : std::vector<mp::Joints>{r.start, retreat_};
    out.trajectory = mp::rest_to_rest(path, cell().arm.limits(), r.now);
    return out;
  }
  std::vector<mp::PlanRequest> requests;

 private:
  mp::Joints via_, retreat_;
};

TEST(PlannerLoop, AForecastPlannerSplicesItsReplanAtTheNextRestKnotWithoutAHalt) {
  const mp::CollisionChecker checker(cell());
  const auto legs = mp::default_task_loop(cell());  // first leg: home → robot_tray
  mp::Joints via{};
  for (const auto& l : cell().robot_locations)
    if (l.name == "robot_output") via = l.joints;  // 0.6 m from the tray
  // The retreat: the base turned 0.4 rad further from the tray than the via point.
  const Eigen::Vector3d tray_tcp = cell().arm.tcp_in_world(legs[0].goal).translation();
  mp::Joints retreat = via, other = via;
  retreat[0] += 0.4;
  other[0] -= 0.4;
  if ((cell().arm.tcp_in_world(other).translation() - tray_tcp).norm() >
      (cell().arm.tcp_in_world(retreat).translation() - tray_tcp).norm())
    retreat = other;
  ScriptedPlanner planner(via, retreat);
  mp::PlannerTraits traits;
  traits.uses_forecast = true;
  traits.replans_on_human = true;
  // The loop certifies at S_p at rest; this geometry (hand on the tray, retreat 0.4 rad away)
  // is laid out for 0.05 m of it: v_h·T_r = 0, Z_d + Z_r = 0.05 m.
  mp::PlannerLoopConfig config;
  config.ssm.reaction_time_s = 0.0;
  config.ssm.human_uncertainty_m = 0.04;
  config.ssm.robot_uncertainty_m = 0.01;
  ASSERT_NEAR(mp::protective_separation_at_rest(config.ssm), 0.05, 1e-12);
  mp::PlannerLoop loop(cell(), checker, planner, traits, config);
  const double dt = 0.002;
  Time now = Time::from_seconds(3);
  mp::Joints q = cell().home;
  // The person, 2.2 m to the left of the tray now; every forecast has the right hand
  // arrive on the tray (the goal) 2.2 s later at 1 m/s and stay there (60 frames of 0.1 s,
  // so the plan's arrival is inside the horizon).
  const Eigen::Vector3d tray = cell().arm.tcp_in_world(legs[0].goal).translation();
  auto hand_left_of_tray = [&](double dx) {
    return person_with_hand_at(tray - Eigen::Vector3d(dx, 0, 0));
  };
  const mp::ObservedSkeleton far = hand_left_of_tray(2.2);
  mp::SkeletonForecast forecast;
  forecast.dt = 0.1;
  mp::ForecastHypothesis to_tray;
  to_tray.probability = 1.0;
  for (int k = 1; k <= 60; ++k)
    to_tray.frames.push_back(hand_left_of_tray(std::max(0.0, 2.2 - 0.1 * k)).position);
  forecast.hypotheses.push_back(to_tray);
  const mp::JointLimits& limits = cell().arm.limits();
  mp::Joints prev_v{};
  double worst_accel_ratio = 0;
  std::optional<Time> spliced_at, reached_via;
  double via_time_planned = 0;
  mp::LoopOutput out;
  for (int i = 0; i < 20000 && planner.requests.size() < 3; ++i) {
    const double t = i * dt;
    loop.on_joint_state(now, q);
    if (t >= 0.5) {  // the person is seen from 0.5 s on, and forecast every 0.1 s
      loop.on_skeleton(now, far, true);
      if (i % 50 == 0) {
        forecast.stamp = now;
        loop.on_forecast(forecast);
      }
    }
    out = loop.step(now, dt);
    ASSERT_TRUE(out.setpoint);
    mp::Joints v{};
    for (std::size_t j = 0; j < 6; ++j) {
      v[j] = ((*out.setpoint)[j] - q[j]) / dt;
      if (i > 0)
        worst_accel_ratio = std::max(worst_accel_ratio,
                                     std::abs(v[j] - prev_v[j]) / dt / limits.max_acceleration[j]);
    }
    prev_v = v;
    q = *out.setpoint;
    if (!spliced_at && out.status.replan_splices == 1) {
      spliced_at = now;
      ASSERT_EQ(planner.requests.size(), 2U);
      // Planned from the via point (exactly), for the instant the arm gets there.
      EXPECT_EQ(planner.requests[1].start, via);
      via_time_planned = harc::to_seconds(planner.requests[1].now - now);
      EXPECT_GT(via_time_planned, 0.0);
    }
    if (spliced_at && !reached_via) {
      bool there = true;
      // The junction is a rest knot: the arm passes it at ~0 speed (within 1e-5 rad for
      // ±4 ms at 1.4 rad/s²).
      for (std::size_t j = 0; j < 6; ++j) there = there && std::abs(q[j] - via[j]) < 1e-5;
      if (there) reached_via = now;
    }
    now += harc::from_seconds(dt);
  }
  ASSERT_TRUE(spliced_at) << "no splice; halts " << out.status.replan_halts << ", requests "
                          << planner.requests.size() << ", failures " << out.status.plan_failures;
  ASSERT_TRUE(reached_via);
  EXPECT_EQ(out.status.replan_halts, 0);
  EXPECT_EQ(out.status.replan_splices, 1);
  // The arm kept going: it reached the junction when the plan said (no braking for it).
  EXPECT_NEAR(harc::to_seconds(*reached_via - *spliced_at), via_time_planned, 4 * dt);
  // Then it retreated instead of going on into the hand.
  for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(q[j], retreat[j], 1e-4);
  // Velocity continuous across the splice: accelerations within the limits (5 % for the
  // finite difference at the trapezoids' corners).
  EXPECT_LE(worst_accel_ratio, 1.05);
  EXPECT_EQ(loop.executor_counters().protective_stops, 0);
}

}  // namespace
