// planner_scenario — the thesis's concurrent pick-and-place on simulated time (scenario.hpp).
//   planner_scenario --episodes N --seed S --planner harc|thesis|stop_and_go|rrt_current
//   [--surprise]
//                    [--json OUT] [--png OUT] [--tasks N] [--cell FILE] [--model FILE]
//                    [--max-episode-s S] [--budget-ms MS] [--cache-dir DIR]
//                    [--planning-band-m M] [--planning-near-s S] [--no-retreat]
// Prints the totals; exit 0 when it ran, 2 on bad arguments or files, 1 on a run-time failure.
#include "scenario.hpp"

#include "harc/manipulator_planner/planner_factory.hpp"

#include <harc/base/data_path.hpp>
#include <harc/base/error.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>

namespace mps = harc::manipulator_planner::scenario;

namespace {

constexpr const char* kUsage =
    "usage: planner_scenario --episodes N --seed S --planner NAME [--surprise] [--json OUT]\n"
    "                        [--png OUT] [--tasks N] [--cell FILE] [--model FILE]\n"
    "                        [--max-episode-s S] [--budget-ms MS] [--cache-dir DIR]\n"
    "                        [--planning-band-m M] [--planning-near-s S] [--no-retreat]\n";

struct BadArguments : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double number(const std::string& key, const std::string& text, double lo, double hi) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v >= lo && v <= hi))
    throw BadArguments("--" + key + " " + text + ": expected a number in [" + std::to_string(lo) +
                       ", " + std::to_string(hi) + "]");
  return v;
}

long integer(const std::string& key, const std::string& text, long lo, long hi) {
  const double v = number(key, text, static_cast<double>(lo), static_cast<double>(hi));
  if (v != static_cast<double>(static_cast<long>(v)))
    throw BadArguments("--" + key + " " + text + ": expected an integer");
  return static_cast<long>(v);
}

mps::ScenarioConfig parse(int argc, char** argv, std::string* json, std::string* png) {
  static const std::set<std::string> flags{"surprise", "no-retreat"};
  static const std::set<std::string> valued{
      "episodes",       "seed",  "planner",       "json",      "png",       "tasks",
      "cell",           "model", "max-episode-s", "budget-ms", "cache-dir", "planning-band-m",
      "planning-near-s"};
  std::map<std::string, std::string> kv;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0) throw BadArguments("unexpected argument '" + a + "'");
    const std::string key = a.substr(2);
    if (flags.count(key)) {
      kv[key] = "1";
    } else if (valued.count(key)) {
      if (i + 1 >= argc) throw BadArguments("--" + key + " needs a value");
      kv[key] = argv[++i];
    } else {
      throw BadArguments("unknown option '" + a + "'");
    }
  }
  for (const char* required : {"episodes", "seed", "planner"})
    if (!kv.count(required)) throw BadArguments(std::string("--") + required + " is required");
  mps::ScenarioConfig c;
  c.episodes = static_cast<int>(integer("episodes", kv["episodes"], 1, 100000));
  c.seed = static_cast<std::uint64_t>(integer("seed", kv["seed"], 0, 1000000000));
  c.planner = kv["planner"];
  bool known = false;
  for (const auto& n : harc::manipulator_planner::planner_names()) known = known || n == c.planner;
  if (!known) throw BadArguments("--planner " + c.planner + ": unknown planner");
  c.surprise = kv.count("surprise") != 0;
  c.retreat = kv.count("no-retreat") == 0;
  if (kv.count("tasks")) c.tasks = static_cast<int>(integer("tasks", kv["tasks"], 1, 1000));
  if (kv.count("max-episode-s"))
    c.max_episode_s = number("max-episode-s", kv["max-episode-s"], 1, 36000);
  if (kv.count("budget-ms")) c.plan_budget_s = number("budget-ms", kv["budget-ms"], 1, 10000) / 1e3;
  if (kv.count("planning-near-s"))
    c.planning_near_s = number("planning-near-s", kv["planning-near-s"], 0.01, 60);
  if (kv.count("planning-band-m"))
    c.planning_band_m = number("planning-band-m", kv["planning-band-m"], 0, 1);
  c.cell_file = kv.count("cell") ? kv["cell"] : harc::data_path("deploy/cells/shared_table.yaml");
  c.gmm_model = kv.count("model")
                    ? kv["model"]
                    : harc::data_path("components/skeleton_forecaster/models/gmm_default.bin");
  for (const std::string* f : {&c.cell_file, &c.gmm_model})
    if (!std::ifstream(*f)) throw BadArguments("cannot read " + *f);
  if (kv.count("cache-dir")) c.cache_dir = kv["cache-dir"];
  if (kv.count("json")) *json = kv["json"];
  if (kv.count("png")) *png = kv["png"];
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  mps::ScenarioConfig config;
  std::string json, png;
  try {
    config = parse(argc, argv, &json, &png);
  } catch (const BadArguments& e) {
    std::cerr << "planner_scenario: " << e.what() << "\n" << kUsage;
    return 2;
  }
  mps::Summary summary;
  try {
    summary = mps::run(config);
  } catch (const harc::ConfigError& e) {  // a cell or model file that does not parse
    std::cerr << "planner_scenario: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "planner_scenario: " << e.what() << "\n";
    return 1;
  }
  const std::string text = mps::to_json(config, summary);
  try {
    if (!json.empty()) {
      std::ofstream out(json);
      out << text;
      if (!out) throw harc::IoError("cannot write " + json);
    }
    if (!png.empty())
      mps::write_png(png, harc::manipulator_planner::load_cell(config.cell_file),
                     summary.episodes.front());
  } catch (const std::exception& e) {
    std::cerr << "planner_scenario: " << e.what() << "\n";
    return 1;
  }
  std::printf(
      "%s: %zu episodes%s, collisions %d, min separation %.3f m, time below S_p %.2f s, stops "
      "%lld, slowdowns %lld, idle %.1f s, completion %.2f s/episode, replan p50 %.2f ms p99 "
      "%.2f ms, tasks %d\n",
      config.planner.c_str(), summary.episodes.size(), config.surprise ? " (surprise)" : "",
      summary.collisions, summary.min_separation_m, summary.time_below_sp_s,
      static_cast<long long>(summary.stops), static_cast<long long>(summary.slowdowns),
      summary.idle_time_s, summary.completion_time_s, summary.replan_p50_ms, summary.replan_p99_ms,
      summary.tasks_completed);
  return 0;
}
