#include "harc/manipulator_planner/planner_factory.hpp"

#include "harc/manipulator_planner/baseline_planners.hpp"
#include "harc/manipulator_planner/roadmap_cache.hpp"
#include "harc/manipulator_planner/sipp_planner.hpp"
#include "harc/manipulator_planner/speed_separation.hpp"
#include "harc/manipulator_planner/thesis_planner.hpp"

#include <harc/base/diagnostics.hpp>

#include <harc/base/error.hpp>

namespace harc::manipulator_planner {

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names{"harc", "thesis", "stop_and_go", "rrt_current"};
  return names;
}

NamedPlanner make_planner(const std::string& name, const Cell& cell,
                          const CollisionChecker& checker, const PlannerSetup& setup) {
  NamedPlanner out;
  if (name == "harc" || name == "thesis") {
    Diagnostics diagnostics;
    CachedRoadmap cached =
        load_or_build_roadmap(setup.cell_file, setup.cache_dir, RoadmapOptions{}, diagnostics);
    // The clearance the reactive layer lets the arm keep moving at (see planning_clearance).
    const TimelineOptions timeline = forecast_timeline_options(setup.ssm, true);
    if (name == "harc") {
      SippOptions options;
      options.timeline = timeline;
      out.planner = std::make_unique<SippPlanner>(cell, std::move(cached.roadmap), options);
      out.traits.retreats = true;  // harc's own: the thesis and the baselines wait
    } else {
      ThesisPlannerOptions options;
      options.timeline = timeline;
      out.planner = std::make_unique<ThesisPlanner>(cell, std::move(cached.roadmap), options);
    }
    out.traits.uses_forecast = true;
    out.traits.replans_on_human = true;
  } else if (name == "stop_and_go") {
    out.planner = std::make_unique<StopAndGoPlanner>(cell, checker);
  } else if (name == "rrt_current") {
    RrtConfig rc;
    rc.seed = setup.seed;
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
