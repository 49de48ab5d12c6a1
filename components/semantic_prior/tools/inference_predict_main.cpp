// semantic_prior_predict: the three priors of a semantic map by whole-map inference
// (inference.hpp), written as OUT/{occupancy,stop,speed}.npy (float32 H x W) and heatmap PNGs
// over the map; prints the inference time.
//
//   semantic_prior_predict --map MAP.yaml [--model DIR|FILE] --out DIR [--stride 32]
//                          [--threads 2]
//
// --model: a model file, or a folder holding model.pt (what semantic_prior_train writes); the
// default is the shipped model. Exit status 2 for a bad command line, map or model file.
#include <harc/base/data_path.hpp>
#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/introspection/cli_args.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "harc/semantic_prior/heatmap.hpp"
#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/inference_process.hpp"
#include "harc/semantic_prior/npy.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

// The shipped model, under the data root (harc::data_path).
#define HARC_SEMANTIC_PRIOR_MODEL_DIR "components/semantic_prior/models"

namespace sp = harc::semantic_prior;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: semantic_prior_predict --map MAP.yaml [--model DIR|FILE] --out DIR [--stride S]\n"
    "                              [--threads T]\n"
    "  --model   model file or folder with model.pt (default: the shipped model,\n"
    "            " HARC_SEMANTIC_PRIOR_MODEL_DIR
    "/model.pt)\n"
    "  --stride  px between crop origins, 1..crop (default crop / 2)\n"
    "  --threads threads the crops are split over (default 2)\n";

int run(const harc::introspection::Args& a) {
  if (a.flag("--help") || a.flag("-h")) {
    std::cout << kUsage;
    return 0;
  }
  const auto map_path = a.value("--map"), out = a.value("--out");
  if (!map_path || !out) throw harc::UsageError("--map and --out are required");
  fs::path model_path = a.value("--model").value_or(harc::data_path(HARC_SEMANTIC_PRIOR_MODEL_DIR));
  if (fs::is_directory(model_path)) model_path /= "model.pt";
  const int threads = static_cast<int>(
      a.integer("--threads", sp::kDefaultInferenceThreads, 1, sp::kMaxInferenceWorkers));
  sp::apply_inference_process_settings(sp::InferenceProcessSettings{});
  const sp::SemanticMap map = sp::read_semantic_map(*map_path);
  const sp::PriorModel model = sp::PriorModel::load(model_path.string());
  sp::InferenceConfig cfg;
  cfg.workers = threads;
  cfg.stride =
      static_cast<int>(a.integer("--stride", model.config().crop / 2, 1, model.config().crop));
  const auto t0 = std::chrono::steady_clock::now();
  const sp::PriorMaps priors = sp::predict_map(map, model, cfg);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  fs::create_directories(*out);
  const fs::path o(*out);
  sp::write_npy((o / "occupancy.npy").string(), priors.occupancy);
  sp::write_npy((o / "stop.npy").string(), priors.stop);
  sp::write_npy((o / "speed.npy").string(), priors.speed);
  sp::write_heatmap_png((o / "occupancy.png").string(), priors.occupancy, map);
  sp::HeatmapOptions unit;
  unit.max_value = 1.0F;
  sp::write_heatmap_png((o / "stop.png").string(), priors.stop, map, {}, unit);
  sp::write_heatmap_png((o / "speed.png").string(), priors.speed, map);
  std::printf(
      "%s: %d x %d map, %s model (%lld parameters), stride %d: inference %.1f ms (%d "
      "thread%s)\n",
      map_path->c_str(), map.width, map.height, sp::to_string(model.config().kind).c_str(),
      static_cast<long long>(model.parameter_count()), cfg.stride, ms, threads,
      threads == 1 ? "" : "s");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return harc::run_tool("semantic_prior_predict", kUsage, [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    const harc::introspection::Args a(args, {"--help", "-h"},
                                      {"--map", "--model", "--out", "--stride", "--threads"});
    return run(a);
  });
}
