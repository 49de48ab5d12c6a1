// walker_behaviour_map: the offline behavioural map of a map (thesis §4.4): roadmap, 1800
// balanced reference paths, Net1 + Net2 trained on their segments, the 1 m behaviour grid,
// a PNG and a report, all written into --out. docs/walker_arbitration.md, "Offline
// behavioural map".
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "harc/base/error.hpp"
#include "harc/base/tool_main.hpp"
#include "harc/introspection/cli_args.hpp"
#include "harc/walker_arbitration/behaviour_grid_io.hpp"
#include "harc/walker_arbitration/behaviour_map_render.hpp"
#include "harc/walker_arbitration/maneuver_training.hpp"
#include "harc/walker_arbitration/path_dataset.hpp"
#include "harc/walker_arbitration/roadmap.hpp"

namespace wa = harc::walker_arbitration;

namespace {

constexpr const char* kUsage =
    "usage: walker_behaviour_map --map FILE.yaml --out DIR [--seed N] [--paths 1800]\n"
    "                            [--epochs 300] [--patience 10] [--density 4] [--clearance 0.4]\n"
    "                            [--stride 0.25] [--threshold 0.2] [--max-segments 6000]\n"
    "                            [--quiet]\n"
    "Builds the behavioural map of a map_server map: PRM roadmap (density nodes/m², clearance\n"
    "m), --paths balanced reference paths, Net1 + Net2 trained on their segments (at most\n"
    "--epochs, early stopping after --patience), the behaviour grid, a PNG and report.md.\n"
    "Writes DIR/{maneuver_nets.txt,behaviour_grid.txt,behaviour_map.png,report.md}.\n"
    "Seeded: the same command writes the same files bit for bit. Exit 2 on bad arguments.\n";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string percent(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * v << " %";
  return s.str();
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

int run(const harc::introspection::Args& a, const std::string& command_line) {
  if (a.flag("-h") || a.flag("--help")) {
    std::cout << kUsage;
    return 0;
  }
  if (!a.positionals().empty())
    throw harc::UsageError("unexpected argument '" + a.positionals()[0] + "'");
  const auto map_path = a.value("--map");
  const auto out = a.value("--out");
  if (!map_path || !out) throw harc::UsageError("--map and --out are required");
  const auto seed = static_cast<std::uint32_t>(a.integer("--seed", 1, 0, 4294967295LL));
  wa::RoadmapOptions ro;
  ro.seed = seed;
  ro.density = a.number("--density", ro.density, 0.01, 100.0);
  ro.clearance = a.number("--clearance", ro.clearance, 0.01, 5.0);
  wa::PathSetOptions po;
  po.seed = seed;
  po.paths = static_cast<int>(a.integer("--paths", po.paths, 3, 1'000'000));
  po.segment_stride = a.number("--stride", po.segment_stride, 0.01, 10.0);
  po.turn_threshold = a.number("--threshold", po.turn_threshold, 0.01, 3.0);
  wa::TrainOptions to;
  to.seed = seed;
  to.patience = 10;  // the shipped runs: training on this 2-core machine is the long part
  to.max_epochs = static_cast<int>(a.integer("--epochs", to.max_epochs, 1, 100'000));
  to.patience = static_cast<int>(a.integer("--patience", to.patience, 1, 100'000));
  const auto max_segments =
      static_cast<std::size_t>(a.integer("--max-segments", 6'000, 30, 10'000'000));
  const bool quiet = a.flag("--quiet");
  std::ostream& log = std::cerr;
  if (!quiet) to.progress = &log;

  // OMPL's process-wide seed first, before anything draws from it (the roadmap samples from
  // its own seeded generator as well, so this is belt and braces).
  ompl::RNG::setSeed(seed == 0 ? 1 : seed);
  const auto t0 = std::chrono::steady_clock::now();
  const wa::OccupancyMap map = wa::OccupancyMap::load(*map_path);
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(*out, ec);
  if (ec || !fs::is_directory(*out))
    throw harc::UsageError("--out " + *out + ": cannot create the folder" +
                           (ec ? ": " + ec.message() : std::string()));

  const wa::Roadmap roadmap = wa::build_roadmap(map, ro);
  log << "roadmap: " << roadmap.nodes.size() << " nodes, " << roadmap.edges.size() << " edges over "
      << fixed(roadmap.free_area_m2, 1) << " m² (" << fixed(seconds_since(t0), 1) << " s)\n";
  if (roadmap.nodes.size() < 2)
    throw harc::ConfigError(*map_path + ": the map has no free space " + "at the clearance of " +
                            fixed(ro.clearance, 2) + " m");

  const wa::PathSet paths = wa::generate_paths(roadmap, map, po);
  log << "paths: " << paths.paths.size() << " of " << po.paths << " (left/right/straight "
      << paths.paths_per_class[0] << "/" << paths.paths_per_class[1] << "/"
      << paths.paths_per_class[2] << ") from " << paths.attempts << " pairs, "
      << paths.plan_failures << " not planned (" << fixed(seconds_since(t0), 1) << " s)\n";
  if (static_cast<int>(paths.paths.size()) < po.paths)
    log << "warning: the map gave only " << paths.paths.size() << " balanced paths of " << po.paths
        << " (a class ran short of paths)\n";

  std::vector<wa::LabelledSegment> segments;
  std::array<std::size_t, wa::kManeuverCount> raw_count{};
  for (std::size_t k = 0; k < paths.paths.size(); ++k)
    for (wa::LabelledSegment& s :
         wa::curve_segments(paths.paths[k].curve, po.segment_stride, po.turn_threshold)) {
      ++raw_count[static_cast<std::size_t>(s.label)];
      s.path = static_cast<int>(k);
      segments.push_back(std::move(s));
    }
  std::vector<wa::LabelledSegment> balanced = wa::balance_segments(std::move(segments), seed);
  if (balanced.size() > max_segments) balanced.resize(max_segments - max_segments % 3);
  log << "segments: " << raw_count[0] << "/" << raw_count[1] << "/" << raw_count[2]
      << " (left/right/straight), " << balanced.size() << " balanced for training\n";
  if (balanced.size() < 30)
    throw harc::ConfigError(*map_path + ": only " + std::to_string(balanced.size()) +
                            " balanced segments: the map has too few turns or straight runs");

  const wa::TrainedNets trained = wa::train_maneuver_nets(balanced, to);
  const wa::ValidationReport& r = trained.report;
  log << "trained in " << fixed(r.seconds, 1) << " s: Net2 validation accuracy "
      << percent(r.accuracy) << " (mean per class " << percent(r.mean_accuracy) << ")\n";

  wa::BehaviourGrid grid = wa::make_behaviour_grid(map);
  std::size_t entries = 0, used_cells = 0;
  for (const wa::GeneratedPath& p : paths.paths)
    wa::add_trajectory(grid, p.curve, po.turn_threshold);
  for (const auto& c : grid.cells) entries += c.size(), used_cells += !c.empty();

  const fs::path dir(*out);
  wa::write_maneuver_nets(trained.nets, (dir / "maneuver_nets.txt").string());
  wa::write_behaviour_grid(grid, (dir / "behaviour_grid.txt").string());
  wa::render_behaviour_map(map, roadmap, grid, (dir / "behaviour_map.png").string());

  std::ostringstream rep;
  const char* names[] = {"Left", "Right", "Straight"};
  rep << "# Behavioural map of `" << *map_path << "`\n\n"
      << "Written by `" << command_line << "` (no timings here: the file is reproducible).\n\n"
      << "- roadmap: " << roadmap.nodes.size() << " nodes, " << roadmap.edges.size()
      << " edges over " << fixed(roadmap.free_area_m2, 1) << " m² of free space with "
      << fixed(ro.clearance, 2) << " m clearance (" << fixed(ro.density, 1) << " nodes/m²)\n"
      << "- paths: " << paths.paths.size() << " (Left/Right/Straight " << paths.paths_per_class[0]
      << "/" << paths.paths_per_class[1] << "/" << paths.paths_per_class[2] << ") from "
      << paths.attempts << " start/goal pairs, " << paths.plan_failures << " not planned\n"
      << "- segments every " << po.segment_stride << " m, label threshold " << po.turn_threshold
      << " rad: " << raw_count[0] << "/" << raw_count[1] << "/" << raw_count[2]
      << "; balanced: " << balanced.size() << " (train " << r.train_count << ", validation "
      << r.validation_count << ")\n"
      << "- Net1: " << r.net1_epochs << " epochs (best " << r.net1_best_epoch
      << "), validation MSE " << r.net1_validation_mse << " (normalised)\n"
      << "- Net2: " << r.net2_epochs << " epochs (best " << r.net2_best_epoch << ")\n"
      << "- joint fine-tuning: " << r.joint_epochs << " epochs (best " << r.joint_best_epoch
      << ")\n"
      << "- behaviour grid: " << grid.width << " × " << grid.height << " cells of "
      << grid.cell_size << " m, " << used_cells << " with entries, " << entries << " entries\n\n"
      << "## Net2 on the validation set (thesis Table 4.2 layout)\n\n"
      << "| true \\ predicted | Left | Right | Straight | accuracy |\n|---|---|---|---|---|\n";
  for (int c = 0; c < wa::kManeuverCount; ++c) {
    const auto& row = r.confusion[static_cast<std::size_t>(c)];
    rep << "| " << names[c] << " | " << row[0] << " | " << row[1] << " | " << row[2] << " | "
        << percent(r.class_accuracy[static_cast<std::size_t>(c)]) << " |\n";
  }
  rep << "| mean | | | | " << percent(r.mean_accuracy) << " |\n\n"
      << "Overall " << percent(r.accuracy) << " (target ≥ 90 %; thesis: Left 88.4 %, Right "
      << "88.3 %, Straight 76.8 %, mean 84.3 %).\n\n"
      << "## Net1 reconstruction RMSE on the validation set (thesis Table 4.1 layout)\n\n"
      << "| | x [m] | y [m] | cos θ | sin θ | κ [1/m] |\n|---|---|---|---|---|---|\n| RMSE |";
  for (double v : r.net1_rmse) rep << " " << fixed(v, 4) << " |";
  rep << "\n| thesis | 0.0076 | 0.0118 | 0.0293 | 0.0449 | 0.0241 |\n";
  std::ofstream(dir / "report.md", std::ios::binary | std::ios::trunc) << rep.str();
  if (!quiet) std::cout << rep.str();
  log << "wrote " << (dir / "maneuver_nets.txt").string() << ", behaviour_grid.txt, "
      << "behaviour_map.png, report.md (" << fixed(seconds_since(t0), 1) << " s in all)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string command_line = "walker_behaviour_map";
  for (const std::string& s : args) command_line += " " + s;
  return harc::run_tool("walker_behaviour_map", kUsage, [&] {
    const harc::introspection::Args a(
        args, {"-h", "--help", "--quiet"},
        {"--map", "--out", "--seed", "--paths", "--epochs", "--patience", "--density",
         "--clearance", "--stride", "--threshold", "--max-segments"});
    return run(a, command_line);
  });
}
