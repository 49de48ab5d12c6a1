#pragma once
// Planners by name, for the component's `planner` parameter and planner_scenario's
// --planner: "harc" (SIPP over the cached roadmap, sipp_planner.hpp), "thesis" (PRM +
// time-variant A* + potential, thesis_planner.hpp), "stop_and_go" and "rrt_current"
// (baseline_planners.hpp). harc and thesis load or build the cell's roadmap in
// PlannerSetup::cache_dir (roadmap_cache.hpp) and keep planning_clearance(setup.ssm) from
// the predicted person (speed_separation.hpp): the loop must be given the same SsmConfig.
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

struct PlannerSetup {
  std::string cell_file;   ///< the file `cell` was read from (the roadmap cache's key)
  std::string cache_dir;   ///< where roadmaps are cached
  std::uint32_t seed = 1;  ///< for planners that sample (OMPL's seed is process-wide)
  SsmConfig ssm;           ///< the reactive layer's (PlannerLoopConfig::ssm)
};

/// @throws ConfigError for a name not in planner_names() or a roadmap that cannot be built
NamedPlanner make_planner(const std::string& name, const Cell& cell,
                          const CollisionChecker& checker, const PlannerSetup& setup);

}  // namespace harc::manipulator_planner
