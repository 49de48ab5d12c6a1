#pragma once
// harc parameters as Foxglove sees them. harc's parameter services carry values as one line
// of YAML plus a type code (harc::ParameterType: 1 bool, 2 integer, 3 double, 4 string,
// 5 double[], 6 integer[], 7 string[]); the protocol carries JSON values under names
// "/<node>.<parameter>" (ROS 2 foxglove_bridge's "node.param" with the node's full name).
// JSON text is YAML 1.2 flow, so a JSON value is handed to harc as it is (json.dump()) and
// harc checks type and range. DDS-free.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace harc::foxglove {

struct ParameterName {
  std::string node;       ///< instance name, without '/'
  std::string parameter;  ///< the component's parameter name
};

/// "/demo_talker.rate_hz" → {demo_talker, rate_hz}. @throws FormatError without a node part
/// or a '.', or with an empty part.
ParameterName split_parameter_name(const std::string& full);
/// {demo_talker, rate_hz} → "/demo_talker.rate_hz".
std::string join_parameter_name(const std::string& node, const std::string& parameter);

/// A harc parameter value (YAML text of type `type`) as JSON. @throws FormatError when the
/// text does not hold a value of that type or the type code is unknown.
nlohmann::json parameter_to_json(const std::string& yaml_text, uint8_t type);
/// The YAML text harc's ~/set_parameters takes for a JSON value. @throws FormatError for
/// null (ROS 2's "unset", which harc parameters do not have) and objects.
std::string json_to_parameter_text(const nlohmann::json& value);

}  // namespace harc::foxglove
