// libFuzzer target: cell files (YAML text → Cell, including the IK check of every robot
// location). Any input must load or throw a harc::Error; never crash, hang or leak.
#include "harc/manipulator_planner/cell.hpp"

#include <harc/base/error.hpp>
#include <harc/base/yaml.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)harc::manipulator_planner::parse_cell(harc::yaml::load_string(text, "fuzz.yaml"));
  } catch (const harc::Error&) {
    // rejected with a message: what bad input must get
  }
  return 0;
}
