// walker_user_walk: the simulated user alone with the simulated walker (no bridge, no
// guidance: the drives stay disabled), for each of N seeds, on simulated time in 1 ms steps
// and as fast as the machine allows. It characterises the user model (docs/walker_sim.md):
//   walker_user_walk --map FILE.yaml --start X,Y,TH --goal X,Y,TH
//                    [--user compliant|deviating|opposing] [--seeds N] [--limit S]
//                    [--trace FILE.csv]
// One line per seed (reached, time, path length, collisions, minimum clearance, largest and
// mean |lane offset| from the user's own centre line), then the means; --trace writes every
// 10 ms of every seed as CSV (seed, t, pose, speed, clearance, collisions, user phase, target,
// lane offset) for plots. Exit 2 on bad arguments
// or files.
#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "harc/walker_can_sim/walker_world_sim.hpp"

namespace harc::walker_can_sim {
namespace {

constexpr const char* kUsage =
    "usage: walker_user_walk --map FILE.yaml --start X,Y,TH --goal X,Y,TH\n"
    "                        [--user compliant|deviating|opposing] [--seeds N] [--limit S]\n"
    "                        [--trace FILE.csv]\n";

std::map<std::string, std::string> parse_args(int argc, char** argv) {
  std::map<std::string, std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    static const char* known[] = {"--map",   "--start", "--goal", "--user",
                                  "--seeds", "--limit", "--trace"};
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) throw UsageError("unknown option '" + key + "'\n" + kUsage);
    if (i + 1 >= argc) throw UsageError(key + " needs a value");
    args[key.substr(2)] = argv[++i];
  }
  for (const char* k : {"map", "start", "goal"})
    if (!args.count(k)) throw UsageError(std::string("--") + k + " is required\n" + kUsage);
  return args;
}

Pose2 parse_pose(const std::string& option, const std::string& text) {
  std::istringstream in(text);
  double v[3];
  char comma = 0;
  if (!(in >> v[0] >> comma >> v[1] >> comma >> v[2]) || !in.eof() || !std::isfinite(v[0]) ||
      !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    throw UsageError("--" + option + " '" + text + "': expected X,Y,TH");
  }
  return {v[0], v[1], v[2]};
}

double parse_number(const std::string& option, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(v >= lo && v <= hi))
    throw UsageError("--" + option + " '" + text + "': expected a number in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

int run(int argc, char** argv) {
  const auto args = parse_args(argc, argv);
  const OccupancyMap map = OccupancyMap::load(args.at("map"));
  const Pose2 start = parse_pose("start", args.at("start"));
  const Pose2 goal = parse_pose("goal", args.at("goal"));
  UserBehaviour behaviour = UserBehaviour::kCompliant;
  if (args.count("user")) {
    try {
      behaviour = parse_user_behaviour(args.at("user"));
    } catch (const InvalidArgument& e) {
      throw UsageError(std::string("--user: ") + e.what());
    }
  }
  const int seeds = args.count("seeds")
                        ? static_cast<int>(parse_number("seeds", args.at("seeds"), 1, 10000))
                        : 20;
  const double limit_s =
      args.count("limit") ? parse_number("limit", args.at("limit"), 1, 86400) : 300.0;
  if (!(initial_world_state(map, WorldParams{}, start).clearance > 0.0))
    throw UsageError("--start: the walker's footprint touches a wall there");

  std::FILE* trace = nullptr;
  if (args.count("trace")) {
    trace = std::fopen(args.at("trace").c_str(), "w");
    if (!trace) throw IoError("--trace " + args.at("trace") + ": cannot write");
    std::fprintf(trace,
                 "seed,t,x,y,theta,v,clearance,collisions,phase,target_x,target_y,"
                 "lane_offset\n");
  }
  std::printf(
      "seed reached time_s path_m collisions min_clearance_m max_lane_offset_m "
      "mean_lane_offset_m\n");
  int reached = 0;
  double sum_time = 0, sum_path = 0, sum_max_off = 0, sum_mean_off = 0, least_clearance = 1e9;
  unsigned collisions = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    WalkerSim sim;
    WalkerWorldSim world(sim, map, start, behaviour, UserParams::for_behaviour(behaviour),
                         static_cast<std::uint64_t>(seed));
    const RouteStatus status = world.set_goal(goal);
    if (status != RouteStatus::kFound)
      throw UsageError(std::string("the user finds no route: ") + to_string(status));
    Duration t{0};
    sim.start(t);
    double max_off = 0, mean_off = 0;
    long samples = 0;
    while (t.count() < limit_s * 1e9 && !world.user().arrived()) {
      world.step(t += std::chrono::milliseconds(1));
      const double off = std::fabs(world.user().intent().lane_offset_m);
      max_off = std::max(max_off, off);
      mean_off += off;
      ++samples;
      if (trace && samples % 10 == 0) {
        const WorldState& w = world.world();
        const UserIntent& in = world.user().intent();
        std::fprintf(trace, "%d,%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%u,%d,%.3f,%.3f,%.3f\n", seed,
                     std::chrono::duration<double>(t).count(), w.pose.x, w.pose.y, w.pose.theta,
                     w.v, w.clearance, w.collisions, static_cast<int>(in.phase), in.target.x,
                     in.target.y, in.lane_offset_m);
      }
    }
    mean_off /= std::max(1L, samples);
    const WorldState& w = world.world();
    const double time_s = std::chrono::duration<double>(t).count();
    std::printf("%d %s %.2f %.2f %u %.3f %.3f %.3f\n", seed, world.user().arrived() ? "yes" : "no",
                time_s, w.path_length, w.collisions, w.min_clearance, max_off, mean_off);
    reached += world.user().arrived() ? 1 : 0;
    sum_time += time_s;
    sum_path += w.path_length;
    sum_max_off += max_off;
    sum_mean_off += mean_off;
    collisions += w.collisions;
    least_clearance = std::min(least_clearance, w.min_clearance);
  }
  std::printf(
      "# %s: reached %d/%d, mean time %.2f s, mean path %.2f m, collisions %u, least "
      "clearance %.3f m, mean max |lane offset| %.3f m, mean |lane offset| %.3f m\n",
      to_string(behaviour), reached, seeds, sum_time / seeds, sum_path / seeds, collisions,
      least_clearance, sum_max_off / seeds, sum_mean_off / seeds);
  if (trace) std::fclose(trace);
  return 0;
}

}  // namespace
}  // namespace harc::walker_can_sim

// The usage text travels in the UsageErrors that need it (above), so none is added here.
int main(int argc, char** argv) {
  return harc::run_tool("walker_user_walk", "",
                        [&] { return harc::walker_can_sim::run(argc, argv); });
}
