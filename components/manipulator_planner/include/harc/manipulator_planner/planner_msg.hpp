#pragma once
// Conversions between the manipulator planner's values and its topics (idl/skeleton.idl,
// idl/manipulator.idl, idl/common.idl): the only place that knows both, so the core stays
// free of messages. Every inbound conversion checks shapes and finiteness and says why it
// refused (the component counts and drops what it refuses).
#include <harc/msg/common.hpp>
#include <harc/msg/manipulator.hpp>
#include <harc/msg/skeleton.hpp>

#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/planner_loop.hpp"

#include <optional>
#include <string>
#include <vector>

namespace harc::manipulator_planner {

struct ObservedMsg {
  Time stamp;
  bool tracked = false;
  ObservedSkeleton skeleton;
};

/// /human/skeleton → the observed person. nullopt (with *why) for a wrong joint count, a
/// tracking value outside 0..2 or a non-finite position on a tracked or inferred joint.
std::optional<ObservedMsg> observed_from_msg(const harc_msgs::msg::Skeleton& msg, std::string* why);

/// /human/skeleton_forecast → the forecast. nullopt (with *why) for a joint count other
/// than 25, more than 300 frames, positions of the wrong size, dt outside (0, 1] or a
/// non-finite value (build_occupancy checks the rest: probabilities, lengths).
std::optional<SkeletonForecast> forecast_from_msg(const harc_msgs::msg::SkeletonForecast& msg,
                                                  std::string* why);

/// /ur/joint_states → joints in the order of `names` (each must be present, positions
/// finite); nullopt (with *why) otherwise.
std::optional<Joints> joints_from_msg(const sensor_msgs::msg::JointState& msg,
                                      const std::vector<std::string>& names, std::string* why);

/// /planner/task → legs (each item's pick then place) with the IK solution closest to the
/// previous leg's joints (the first: `cell.home`); nullopt (with *why) for an empty task, a
/// non-finite or non-unit quaternion, or a pose without a solution within the limits.
std::optional<std::vector<TaskLeg>> legs_from_msg(const harc_msgs::msg::PlannerTask& msg,
                                                  const Cell& cell, std::string* why);

/// The plan, for /planner/plan (display): positions and velocities per knot.
trajectory_msgs::msg::JointTrajectory to_msg(const Trajectory& plan,
                                             const std::vector<std::string>& names, Time stamp);

/// /planner/status.
harc_msgs::msg::PlannerStatus to_msg(const LoopStatus& status, Time stamp);

/// /ur/servo.
harc_msgs::msg::JointSetpoint to_setpoint_msg(const Joints& q, Time stamp);

}  // namespace harc::manipulator_planner
