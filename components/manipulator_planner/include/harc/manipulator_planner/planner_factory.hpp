#pragma once
// Planners by name, for the component's `planner` parameter and planner_scenario's
// --planner: "stop_and_go" and "rrt_current" (baseline_planners.hpp). harc's SIPP planner and
// the thesis's planner join this list when they are merged (branch planner-core).
#include "harc/manipulator_planner/cell.hpp"
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/motion_planner.hpp"
#include "harc/manipulator_planner/planner_loop.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace harc::manipulator_planner {

/// The names make_planner accepts.
const std::vector<std::string>& planner_names();

struct NamedPlanner {
  std::unique_ptr<MotionPlanner> planner;
  PlannerTraits traits;
};

/// @param seed for planners that sample (OMPL's seed is process-wide: the first one counts)
/// @throws ConfigError for a name not in planner_names()
NamedPlanner make_planner(const std::string& name, const Cell& cell,
                          const CollisionChecker& checker, std::uint32_t seed = 1);

}  // namespace harc::manipulator_planner
