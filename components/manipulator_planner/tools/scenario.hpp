#pragma once
// planner_scenario's core: the thesis's concurrent pick-and-place (ch. 5.4) in one process on
// simulated time, as fast as the machine allows. Per episode:
//   - the synthetic operator (skeleton_player's generator, a held-out test subject, seeded)
//     across the table doing its own pick-and-place, at 30 Hz; with `surprise`, once at a
//     seeded random moment the right arm reaches into the robot's half at 1.6 m/s (v_h),
//     holds and withdraws — a motion the forecaster never saw;
//   - the GMM/GMR forecaster (skeleton_forecaster's core, committed default model) on every
//     frame;
//   - the PlannerLoop with the chosen planner, at the controller's 500 Hz;
//   - the arm: UrDriver (ur_bridge's core) and UrControllerSim (ur_sim) over loopback TCP,
//     real RTDE and External Control; connected on the wall clock, then stepped in lockstep
//     on simulated time (one controller cycle, then one driver poll, then the loop).
// Ground truth for the metrics: the simulator's joint positions against the played skeleton
// (surprise included), capsule against capsule.
#include "harc/manipulator_planner/cell.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace harc::manipulator_planner::scenario {

struct ScenarioConfig {
  std::string cell_file;
  std::string planner = "stop_and_go";
  std::string gmm_model;           ///< the forecaster's model file
  std::string cache_dir = "/tmp";  ///< roadmap cache (harc, thesis)
  int episodes = 1;
  std::uint64_t seed = 1;
  bool surprise = false;
  int tasks = 3;                ///< pick-and-place cycles per episode
  double max_episode_s = 90.0;  ///< simulated; unfinished tasks count as not completed
  double plan_budget_s = 0.05;
  double planning_band_m = 0.05;  ///< SsmConfig::planning_band_m (harc, thesis)
  double planning_near_s = std::numeric_limits<double>::infinity();  ///< SsmConfig's
  bool retreat = true;  ///< false: harc waits like the others (ablation)
};

struct EpisodeMetrics {
  std::uint64_t seed = 0;
  int collisions = 0;         ///< contacts begun (separation reaching 0)
  int collisions_moving = 0;  ///< of those, begun while the arm was moving
  double contact_time_s = 0;  ///< time in contact
  double min_separation_m = 0;
  double time_below_sp_s = 0;  ///< arm moving while closer than S_p
  std::int64_t stops = 0, slowdowns = 0, replan_halts = 0, plans = 0, plan_failures = 0;
  std::int64_t replan_splices = 0;  ///< re-plans continued from a rest knot without a stop
  std::int64_t retreats = 0;        ///< backed away from a person inside S_p at rest (harc)
  double idle_time_s = 0;           ///< arm at rest outside the dwell at locations
  double completion_time_s = 0;     ///< to the last task's place (or the episode's end)
  int tasks_completed = 0;
  double surprise_at_s = -1;  ///< when the surprise reach began (-1: none)
  std::vector<double> plan_ms;
  // Traces for the PNG (every 20 ms).
  std::vector<double> t, separation, protective;
  std::vector<Eigen::Vector3d> tcp, hand_left, hand_right;
};

struct Summary {
  std::vector<EpisodeMetrics> episodes;
  int collisions = 0, collisions_moving = 0;
  double min_separation_m = 0, time_below_sp_s = 0, idle_time_s = 0, completion_time_s = 0;
  std::int64_t stops = 0, slowdowns = 0, retreats = 0;
  double replan_p50_ms = 0, replan_p99_ms = 0;
  int tasks_completed = 0;
};

/// Runs every episode. @throws ConfigError / IoError for a bad cell or model file or a port
/// that cannot be bound.
Summary run(const ScenarioConfig& config);

std::string to_json(const ScenarioConfig& config, const Summary& summary);
/// Episode `e`'s robot path, hands and separation over time. @throws IoError
void write_png(const std::string& path, const Cell& cell, const EpisodeMetrics& episode);

}  // namespace harc::manipulator_planner::scenario
