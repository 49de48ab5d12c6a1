#pragma once
// Messages <-> core values for the walker_arbitration component (the DDS side of the shell).
// Every *_from_msg returns nullopt for a message that must not reach the controller and says
// why in `why` (the component counts and logs it): non-finite values, negative radii or
// variances, a quaternion far from unit length, more than kMaxObstacles circles, layer sizes
// that disagree with the grid. The to_msg side writes what the controller decided.
#include <harc/msg/common.hpp>
#include <harc/msg/semantic.hpp>
#include <harc/msg/walker.hpp>

#include <optional>
#include <string>
#include <vector>

#include "harc/walker_arbitration/arbitration_controller.hpp"

namespace harc::walker_arbitration {

/// The frame of the walker's map: odometry, goals and plans are in it, priors must be.
inline constexpr const char* kMapFrame = "map";

/// /walker/wheels/state → the controller's input (stamp, encoder ticks, angles, rates).
std::optional<ControllerInput> input_from_msg(const harc_msgs::msg::WheelState& m,
                                              std::string* why);
/// /walker/pose_fix (geometry_msgs/PoseWithCovarianceStamped): yaw from the quaternion, the
/// (x, y, rot z) block of the 6×6 covariance.
std::optional<PoseFix> pose_fix_from_msg(const geometry_msgs::msg::PoseWithCovarianceStamped& m,
                                         std::string* why);
/// /walker/obstacles: the circles, all or none.
std::optional<std::vector<Circle>> obstacles_from_msg(const harc_msgs::msg::WalkerObstacles& m,
                                                      std::string* why);
/// /walker/goal: the target pose.
std::optional<Pose2> goal_from_msg(const harc_msgs::msg::WalkerGoal& m, std::string* why);
/// /semantic/priors: the stop layer (stairs come with the map's dangerous layer: PriorLayers
/// has no class layer). The grid must be axis-aligned (identity orientation) and in the
/// walker's frame, kMapFrame.
std::optional<SemanticPriors> priors_from_msg(const harc_msgs::msg::PriorLayers& m,
                                              std::string* why);

harc_msgs::msg::SteeringTorque torque_to_msg(const ControllerOutput& out, Time stamp,
                                             std::uint32_t seq);
harc_msgs::msg::WalkerOdom odom_to_msg(const ControllerOutput& out, const Covariance3& covariance,
                                       Time stamp);
harc_msgs::msg::Arbitration arbitration_to_msg(const ControllerOutput& out, Time stamp);
/// Only the cells with entries are listed.
harc_msgs::msg::BehaviourMap behaviour_map_to_msg(const BehaviourGrid& grid, Time stamp);

}  // namespace harc::walker_arbitration
