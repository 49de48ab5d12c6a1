#include "harc/ur/robot_state.hpp"

#include <variant>

namespace harc::ur {

using rtde::DataType;

const std::vector<std::string>& output_recipe_names() {
  static const std::vector<std::string> kNames = {
      "timestamp",        "actual_q",   "actual_qd",   "target_q",      "actual_TCP_pose",
      "actual_TCP_force", "robot_mode", "safety_mode", "runtime_state", "speed_scaling"};
  return kNames;
}

const std::vector<DataType>& output_recipe_types() {
  static const std::vector<DataType> kTypes = {
      DataType::kDouble,   DataType::kVector6d, DataType::kVector6d, DataType::kVector6d,
      DataType::kVector6d, DataType::kVector6d, DataType::kInt32,    DataType::kInt32,
      DataType::kUint32,   DataType::kDouble};
  return kTypes;
}

bool to_robot_state(const std::vector<rtde::Value>& v, RobotState* out) {
  const auto& types = output_recipe_types();
  if (v.size() != types.size()) return false;
  for (size_t i = 0; i < v.size(); ++i)
    if (rtde::type_of(v[i]) != types[i]) return false;
  using V6 = std::array<double, 6>;
  out->timestamp = std::get<double>(v[0]);
  out->actual_q = std::get<V6>(v[1]);
  out->actual_qd = std::get<V6>(v[2]);
  out->target_q = std::get<V6>(v[3]);
  out->actual_tcp_pose = std::get<V6>(v[4]);
  out->actual_tcp_force = std::get<V6>(v[5]);
  out->robot_mode = std::get<int32_t>(v[6]);
  out->safety_mode = std::get<int32_t>(v[7]);
  out->runtime_state = std::get<uint32_t>(v[8]);
  out->speed_scaling = std::get<double>(v[9]);
  return true;
}

const char* robot_mode_name(int32_t mode) {
  switch (mode) {
    case -1: return "NO_CONTROLLER";
    case 0: return "DISCONNECTED";
    case 1: return "CONFIRM_SAFETY";
    case 2: return "BOOTING";
    case 3: return "POWER_OFF";
    case 4: return "POWER_ON";
    case 5: return "IDLE";
    case 6: return "BACKDRIVE";
    case 7: return "RUNNING";
    case 8: return "UPDATING_FIRMWARE";
    default: return "UNKNOWN";
  }
}

const char* safety_mode_name(int32_t mode) {
  switch (mode) {
    case 1: return "NORMAL";
    case 2: return "REDUCED";
    case 3: return "PROTECTIVE_STOP";
    case 4: return "RECOVERY";
    case 5: return "SAFEGUARD_STOP";
    case 6: return "SYSTEM_EMERGENCY_STOP";
    case 7: return "ROBOT_EMERGENCY_STOP";
    case 8: return "VIOLATION";
    case 9: return "FAULT";
    case 10: return "VALIDATE_JOINT_ID";
    case 11: return "UNDEFINED_SAFETY_MODE";
    default: return "UNKNOWN";
  }
}

bool is_stopping_safety_mode(int32_t mode) { return mode >= 3 && mode != 4; }

}  // namespace harc::ur
