// semantic_campus_generate: writes a synthetic campus data set (docs/semantic_prior.md).
//
//   semantic_campus_generate --out DIR [--scenes 24] [--seed 1] [--size 256]
//                            [--unlabelled 0] [--duration 900] [--agents-per-minute 24]
//
// Scene i is of layout family i mod (number of families), drawn from a generator forked from
// the seed by i, so a seed gives the same files and a scene does not depend on how many
// others are made. Exit status 2 for a bad command line, 1 for anything else that fails.

#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/base/yaml.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "harc/semantic_prior/campus.hpp"
#include "harc/semantic_prior/crowd_sim.hpp"
#include "harc/semantic_prior/dataset.hpp"

namespace sp = harc::semantic_prior;

namespace {

constexpr const char* kUsage =
    "usage: semantic_campus_generate --out DIR [--scenes N] [--seed S] [--size CELLS]\n"
    "                                [--unlabelled M] [--duration S] [--agents-per-minute R]\n"
    "  --out DIR              output folder (created; index.yaml, scene_NNN_<layout>/, "
    "unlabelled/)\n"
    "  --scenes N             simulated scenes with annotations and priors (default 24)\n"
    "  --seed S               generator seed (default 1)\n"
    "  --size CELLS           map side in cells at 0.4 m (default 256, 64..2048)\n"
    "  --unlabelled M         extra maps without people, for pre-training (default 0)\n"
    "  --duration S           simulated seconds per scene (default 900)\n"
    "  --agents-per-minute R  arrivals per minute (default 24)\n";

std::map<std::string, std::string> parse(int argc, char** argv) {
  std::map<std::string, std::string> kv;
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      kv["help"] = "1";
      continue;
    }
    if (k.rfind("--", 0) != 0) throw harc::UsageError("unexpected argument '" + k + "'");
    k = k.substr(2);
    static const char* const kKnown[] = {
        "out", "scenes", "seed", "size", "unlabelled", "duration", "agents-per-minute"};
    bool known = false;
    for (const char* n : kKnown) known = known || k == n;
    if (!known) throw harc::UsageError("unknown option --" + k);
    if (i + 1 >= argc) throw harc::UsageError("option --" + k + " needs a value");
    kv[k] = argv[++i];
  }
  return kv;
}

long long integer(const std::map<std::string, std::string>& kv, const std::string& k,
                  long long fallback, long long lo, long long hi) {
  const auto it = kv.find(k);
  if (it == kv.end()) return fallback;
  const auto v = harc::yaml::parse_int(it->second);
  if (!v || *v < lo || *v > hi) {
    throw harc::UsageError(
        harc::str("--", k, " '", it->second, "' is not an integer in ", lo, "..", hi));
  }
  return *v;
}

double number(const std::map<std::string, std::string>& kv, const std::string& k, double fallback,
              double lo, double hi) {
  const auto it = kv.find(k);
  if (it == kv.end()) return fallback;
  const auto v = harc::yaml::parse_double(it->second);
  if (!v || *v < lo || *v > hi) {
    throw harc::UsageError(
        harc::str("--", k, " '", it->second, "' is not a number in ", lo, "..", hi));
  }
  return *v;
}

int run(int argc, char** argv) {
  const auto kv = parse(argc, argv);
  if (kv.count("help") != 0) {
    std::cout << kUsage;
    return 0;
  }
  if (kv.count("out") == 0) throw harc::UsageError("--out DIR is required");
  const std::filesystem::path out = kv.at("out");
  const int scenes = static_cast<int>(integer(kv, "scenes", 24, 0, 100000));
  const auto seed = static_cast<std::uint64_t>(integer(kv, "seed", 1, 0, (1LL << 62)));
  sp::CampusConfig campus;
  campus.size = static_cast<int>(integer(kv, "size", 256, 64, 2048));
  const int unlabelled = static_cast<int>(integer(kv, "unlabelled", 0, 0, 1000000));
  sp::CrowdConfig crowd;
  crowd.duration_s = number(kv, "duration", 900.0, 10.0, 86400.0);
  crowd.agents_per_minute = number(kv, "agents-per-minute", 24.0, 0.1, 600.0);

  std::filesystem::create_directories(out);
  const auto& layouts = sp::campus_layouts();
  sp::DatasetIndex index;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::size_t> class_cells(sp::kNumClasses, 0);
  std::vector<int> class_scenes(sp::kNumClasses, 0);
  for (int i = 0; i < scenes; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string& layout = layouts[static_cast<std::size_t>(i) % layouts.size()];
    sp::Rng rng = sp::Rng(seed).fork(static_cast<std::uint64_t>(i) + 1);  // scene i alone
    const sp::CampusScene scene = sp::generate_campus(layout, campus, rng);
    const sp::CrowdResult people = sp::simulate_crowd(scene, crowd, rng);
    char name[64];
    std::snprintf(name, sizeof(name), "scene_%03d_%s", i, layout.c_str());
    const std::filesystem::path dir = out / name;
    std::filesystem::create_directories(dir);
    sp::write_semantic_map(scene.map, (dir / "map.yaml").string());
    sp::write_sdd_annotations((dir / "annotations.txt").string(), people.rows);
    sp::write_sdd_scale((dir / "scale.yaml").string(), people.scale);
    // The priors come from the files just written, as they would for a real SDD scene.
    const sp::GroundTruthPriors priors = sp::priors_from_annotations(dir.string(), {}, {});
    sp::write_scene_priors(dir.string(), priors, scene.map);
    index.scenes.push_back({name, layout, name});
    const auto histogram = scene.map.class_histogram();
    for (int c = 0; c < sp::kNumClasses; ++c) {
      class_cells[static_cast<std::size_t>(c)] += histogram[static_cast<std::size_t>(c)];
      if (histogram[static_cast<std::size_t>(c)] > 0) ++class_scenes[static_cast<std::size_t>(c)];
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("scene %d/%d %-15s %5zu agents (%zu unroutable), %7zu rows, %.2f s\n", i + 1,
                scenes, layout.c_str(), people.agents, people.unroutable, people.rows.size(), secs);
    std::fflush(stdout);
  }
  if (unlabelled > 0) std::filesystem::create_directories(out / "unlabelled");
  for (int j = 0; j < unlabelled; ++j) {
    const std::string& layout = layouts[static_cast<std::size_t>(j) % layouts.size()];
    sp::Rng rng = sp::Rng(seed).fork(0x100000000ULL + static_cast<std::uint64_t>(j));
    const sp::CampusScene scene = sp::generate_campus(layout, campus, rng);
    char name[64];
    std::snprintf(name, sizeof(name), "unlabelled/map_%05d.yaml", j);
    sp::write_semantic_map(scene.map, (out / name).string());
    index.unlabelled.push_back(name);
    if ((j + 1) % 100 == 0 || j + 1 == unlabelled) {
      std::printf("unlabelled %d/%d\n", j + 1, unlabelled);
      std::fflush(stdout);
    }
  }
  sp::write_dataset_index((out / "index.yaml").string(), index);
  if (scenes > 0) {
    std::size_t all = 0;
    for (std::size_t n : class_cells) all += n;
    std::printf("classes over the scenes (share of cells, scenes with the class):\n");
    for (int c = 0; c < sp::kNumClasses; ++c) {
      std::printf("  %2d %-18s %5.1f %%  %d/%d\n", c, sp::class_name(c).c_str(),
                  100.0 * static_cast<double>(class_cells[static_cast<std::size_t>(c)]) /
                      static_cast<double>(all),
                  class_scenes[static_cast<std::size_t>(c)], scenes);
    }
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %d scenes over %zu layouts and %d unlabelled maps to %s in %.1f s\n", scenes,
              std::min<std::size_t>(layouts.size(), static_cast<std::size_t>(scenes)), unlabelled,
              out.string().c_str(), total);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return harc::run_tool("semantic_campus_generate", kUsage, [&] { return run(argc, argv); });
}
