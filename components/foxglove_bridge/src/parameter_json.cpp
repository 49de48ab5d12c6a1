#include "harc/foxglove_bridge/parameter_json.hpp"

#include <harc/base/error.hpp>
#include <harc/base/yaml.hpp>

namespace harc::foxglove {
namespace {

using nlohmann::json;

json scalar(const yaml::Node& n, uint8_t type) {
  switch (type) {
    case 1: return n.as_bool();
    case 2: return n.as_int();
    case 3: return n.as_double();
    case 4: return n.as_string();
    default: throw FormatError("unknown parameter type " + std::to_string(type));
  }
}

}  // namespace

ParameterName split_parameter_name(const std::string& full) {
  const std::size_t start = !full.empty() && full[0] == '/' ? 1 : 0;
  const std::size_t dot = full.find('.', start);
  if (dot == std::string::npos || dot == start || dot + 1 == full.size()) {
    throw FormatError("parameter name '" + full + "' is not /<node>.<parameter>");
  }
  return {full.substr(start, dot - start), full.substr(dot + 1)};
}

std::string join_parameter_name(const std::string& node, const std::string& parameter) {
  return "/" + node + "." + parameter;
}

json parameter_to_json(const std::string& yaml_text, uint8_t type) {
  try {
    const yaml::Node n = yaml::load_string(yaml_text, "parameter value");
    if (type >= 5 && type <= 7) {
      const uint8_t element = type == 5 ? 3 : type == 6 ? 2 : 4;  // double, integer, string
      json list = json::array();
      for (const auto& item : n.items()) list.push_back(scalar(item, element));
      return list;
    }
    return scalar(n, type);
  } catch (const ConfigError& e) {
    throw FormatError("parameter value '" + yaml_text + "': " + e.what());
  }
}

std::string json_to_parameter_text(const json& value) {
  if (value.is_null()) throw FormatError("a parameter cannot be unset (no value given)");
  if (value.is_object()) throw FormatError("a parameter value cannot be an object");
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace harc::foxglove
