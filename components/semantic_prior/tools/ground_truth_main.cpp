// semantic_ground_truth: computes a scene folder's ground-truth priors from its tracks — for
// a Stanford Drone Dataset scene a user brings (map.yaml + map.png drawn over the reference
// image, annotations.txt, scale.yaml) as for a synthetic one (docs/semantic_prior.md).
//
//   semantic_ground_truth --scene DIR [--drop-generated] [--labels Pedestrian,Biker]
//                         [--stop-speed 0.25] [--sigma 0.8]
//
// Writes occupancy/stop/speed/mask .npy and the heatmaps into DIR. Exit status 2 for a bad
// command line or a malformed file (the message names the file and line or pixel).

#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/base/yaml.hpp>

#include <iostream>
#include <sstream>
#include <string>

#include "harc/semantic_prior/dataset.hpp"

namespace sp = harc::semantic_prior;

namespace {

constexpr const char* kUsage =
    "usage: semantic_ground_truth --scene DIR [--drop-generated] [--labels L1,L2]\n"
    "                             [--stop-speed M_PER_S] [--sigma M]\n"
    "  --scene DIR        folder with map.yaml, annotations.txt, scale.yaml; priors written there\n"
    "  --drop-generated   leave out rows SDD's tool interpolated (generated = 1)\n"
    "  --labels L1,L2     only these SDD labels (default: all)\n"
    "  --stop-speed V     below this a track counts as stopped (default 0.25 m/s)\n"
    "  --sigma M          Gaussian smoothing sigma of every layer (default 0.8 m)\n";

double positive(const std::string& flag, const std::string& text) {
  const auto v = harc::yaml::parse_double(text);
  if (!v || *v < 0.0 || *v > 100.0) {
    throw harc::UsageError(harc::str(flag, " '", text, "' is not a number in 0..100"));
  }
  return *v;
}

int run(int argc, char** argv) {
  std::string scene;
  sp::SddTrackOptions tracks;
  sp::GroundTruthConfig config;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw harc::UsageError("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--scene") {
      scene = value();
    } else if (a == "--drop-generated") {
      tracks.keep_generated = false;
    } else if (a == "--labels") {
      std::stringstream list(value());
      for (std::string l; std::getline(list, l, ',');) {
        if (!l.empty()) tracks.labels.insert(l);
      }
    } else if (a == "--stop-speed") {
      config.stop_speed_mps = positive(a, value());
    } else if (a == "--sigma") {
      config.occupancy_sigma_m = config.value_sigma_m = positive(a, value());
    } else {
      throw harc::UsageError("unknown argument '" + a + "'");
    }
  }
  if (scene.empty()) throw harc::UsageError("--scene DIR is required");
  const sp::SemanticMap map = sp::read_semantic_map(scene + "/map.yaml");
  const sp::GroundTruthPriors priors = sp::priors_from_annotations(scene, tracks, config);
  sp::write_scene_priors(scene, priors, map);
  std::size_t cells = 0;
  for (std::uint8_t m : priors.mask) cells += m;
  std::cout << "wrote the priors of " << scene << ": " << cells << " of " << priors.mask.size()
            << " cells with data\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return harc::run_tool("semantic_ground_truth", kUsage, [&] { return run(argc, argv); });
}
