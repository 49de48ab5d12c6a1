#pragma once
// The state the bridge streams from RTDE: the output recipe (names and the types the
// controller must answer with) and the mapping from decoded values to a plain struct.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "harc/ur/rtde_codec.hpp"

namespace harc::ur {

/// One RTDE output sample (units: rad, rad/s, m, N / N·m, s).
struct RobotState {
  double timestamp = 0;                      ///< controller time since start [s]
  std::array<double, 6> actual_q{};          ///< [rad]
  std::array<double, 6> actual_qd{};         ///< [rad/s]
  std::array<double, 6> target_q{};          ///< [rad]
  std::array<double, 6> actual_tcp_pose{};   ///< x, y, z [m], rotation vector [rad], base frame
  std::array<double, 6> actual_tcp_force{};  ///< Fx, Fy, Fz [N], Mx, My, Mz [N·m]
  int32_t robot_mode = -1;
  int32_t safety_mode = 0;
  uint32_t runtime_state =
      0;  ///< 0 stopping, 1 stopped, 2 playing, 3 pausing, 4 paused, 5 resuming
  double speed_scaling = 0;
};

/// The fields of issue 5 in the order the bridge requests them, with their expected types.
const std::vector<std::string>& output_recipe_names();
const std::vector<rtde::DataType>& output_recipe_types();

/// Maps decoded values (in output_recipe_names() order) to a RobotState.
/// @return false when the values do not have the expected types (recipe mismatch).
bool to_robot_state(const std::vector<rtde::Value>& values, RobotState* out);

/// Robot mode names (RTDE robot_mode: -1 no controller … 7 running, 8 updating firmware).
const char* robot_mode_name(int32_t mode);
/// Safety mode names (1 normal, 2 reduced, 3 protective stop, … 11 validate joint id).
const char* safety_mode_name(int32_t mode);
/// True for safety modes in which the arm cannot move (protective stop and worse).
bool is_stopping_safety_mode(int32_t mode);

}  // namespace harc::ur
