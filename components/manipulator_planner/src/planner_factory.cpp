#include "harc/manipulator_planner/planner_factory.hpp"

#include "harc/manipulator_planner/baseline_planners.hpp"

#include <harc/base/error.hpp>

namespace harc::manipulator_planner {

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names{"stop_and_go", "rrt_current"};
  return names;
}

NamedPlanner make_planner(const std::string& name, const Cell& cell,
                          const CollisionChecker& checker, std::uint32_t seed) {
  NamedPlanner out;
  if (name == "stop_and_go") {
    out.planner = std::make_unique<StopAndGoPlanner>(cell, checker);
  } else if (name == "rrt_current") {
    RrtConfig rc;
    rc.seed = seed;
    out.planner = std::make_unique<RrtCurrentPlanner>(cell, checker, rc);
    out.traits.replans_on_human = true;
  } else {
    std::string known;
    for (const auto& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("unknown planner '" + name + "' (known: " + known + ")");
  }
  return out;
}

}  // namespace harc::manipulator_planner
