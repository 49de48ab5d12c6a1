// semantic_prior_evaluate: trained models on the held-out scenes of a data set, the thesis's
// Table 3.7 layout (evaluation.hpp): per prior layer, KL, reverse KL and EMD (m) as mean ±
// std over the scenes, and each model's improvement over the first one.
//
//   semantic_prior_evaluate --data DIR --holdout LAYOUT --model NAME=DIR|FILE [--model ...]
//                           [--stride 32] [--threads 2] [--out results.md]
//
// The occupancy is compared over the whole map, stop and speed on the ground truth's mask
// (metrics.hpp). Exit status 2 for a bad command line, data set or model file.
#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/introspection/cli_args.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "harc/semantic_prior/dataset.hpp"
#include "harc/semantic_prior/evaluation.hpp"
#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/inference_process.hpp"
#include "harc/semantic_prior/metrics.hpp"

namespace sp = harc::semantic_prior;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: semantic_prior_evaluate --data DIR --holdout LAYOUT --model NAME=DIR|FILE [...]\n"
    "                               [--stride S] [--threads T] [--out results.md]\n"
    "  the first --model is the baseline the others' improvements are measured against\n";

int run(const harc::introspection::Args& a) {
  if (a.flag("--help") || a.flag("-h")) {
    std::cout << kUsage;
    return 0;
  }
  const auto data = a.value("--data"), holdout = a.value("--holdout");
  const auto model_args = a.values("--model");
  if (!data || !holdout || model_args.empty())
    throw harc::UsageError("--data, --holdout and --model are required");
  const int threads = static_cast<int>(
      a.integer("--threads", sp::kDefaultInferenceThreads, 1, sp::kMaxInferenceWorkers));
  sp::apply_inference_process_settings(sp::InferenceProcessSettings{});
  std::vector<std::pair<std::string, sp::PriorModel>> models;
  for (const auto& m : model_args) {
    const auto eq = m.find('=');
    if (eq == std::string::npos || eq == 0)
      throw harc::UsageError("--model " + m + ": want NAME=DIR or NAME=FILE");
    fs::path p = m.substr(eq + 1);
    if (fs::is_directory(p)) p /= "model.pt";
    models.emplace_back(m.substr(0, eq), sp::PriorModel::load(p.string()));
  }
  const fs::path root(*data);
  const sp::DatasetIndex index = sp::read_dataset_index((root / "index.yaml").string());
  sp::ResultsTable table;
  int scenes = 0;
  for (const auto& s : index.scenes) {
    if (s.layout != *holdout) continue;
    ++scenes;
    const fs::path sd = root / s.dir;
    const sp::SemanticMap map = sp::read_semantic_map((sd / "map.yaml").string());
    const sp::ScenePriors gt = sp::read_scene_priors(sd.string());
    for (const auto& [name, model] : models) {
      sp::InferenceConfig cfg;
      cfg.stride =
          static_cast<int>(a.integer("--stride", model.config().crop / 2, 1, model.config().crop));
      cfg.workers = threads;
      const auto t0 = std::chrono::steady_clock::now();
      const sp::PriorMaps q = sp::predict_map(map, model, cfg);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const auto occ = sp::evaluate_prior(gt.occupancy, q.occupancy, map.resolution);
      table.add("occupancy", name, s.name, occ);
      table.add("stop", name, s.name, sp::evaluate_prior(gt.stop, q.stop, map.resolution, gt.mask));
      table.add("speed", name, s.name,
                sp::evaluate_prior(gt.speed, q.speed, map.resolution, gt.mask));
      std::printf("%s %s: occupancy KL %.3f rKL %.3f EMD %.2f m (inference %.0f ms)\n",
                  s.name.c_str(), name.c_str(), occ.kl, occ.reverse_kl, occ.emd_m, ms);
    }
  }
  if (scenes == 0) throw harc::UsageError("--holdout " + *holdout + ": no scene of that layout");
  std::ostringstream md;
  for (const auto& layer : table.layers()) {
    md << "\n"
       << layer << " (held-out layout " << *holdout << ", " << scenes << " scenes)\n\n"
       << table.markdown(layer, 3);
    for (std::size_t i = 1; i < models.size(); ++i)
      md << "\n"
         << models[i].first << " vs " << models[0].first << ": KL "
         << 100 * table.improvement(layer, models[0].first, models[i].first, "kl") << " %, EMD "
         << 100 * table.improvement(layer, models[0].first, models[i].first, "emd")
         << " % better\n";
  }
  std::cout << md.str();
  if (const auto out = a.value("--out")) std::ofstream(*out) << md.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return harc::run_tool("semantic_prior_evaluate", kUsage, [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    const harc::introspection::Args a(
        args, {"--help", "-h"},
        {"--data", "--holdout", "--model", "--stride", "--threads", "--out"});
    return run(a);
  });
}
