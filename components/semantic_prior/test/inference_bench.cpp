// Whole-map inference latency (issue 14 target: p50 <= 1 s for a 256 x 256 map, three priors,
// on the 2-core CI machine): a synthetic campus map of each size through predict_map with the
// shipped model (or an untrained ViT of the default size when none is shipped; the cost does
// not depend on the weights), p50 / p90 / max over the runs, JSON with --json.
//   semantic_prior_inference_bench [--runs 20] [--stride 32] [--threads 1] [--model FILE]
//                                  [--json out.json]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "harc/semantic_prior/campus.hpp"
#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/random.hpp"

namespace sp = harc::semantic_prior;

namespace {
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}
}  // namespace

int main(int argc, char** argv) {
  int runs = 20, stride = 32, threads = 1;
  std::string json, model_path = std::string(HARC_SEMANTIC_PRIOR_MODEL_DIR) + "/model.pt";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--stride")) stride = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--model")) model_path = argv[i + 1];
    else if (!std::strcmp(argv[i], "--json")) json = argv[i + 1];
  }
  const bool shipped = std::filesystem::exists(model_path);
  sp::PriorModel model =
      shipped ? sp::PriorModel::load(model_path, threads) : sp::PriorModel(sp::ModelConfig{}, 1);
  std::printf("model: %s (%s, %lld parameters), stride %d, %d thread(s), %d runs\n",
              shipped ? model_path.c_str() : "untrained default ViT",
              sp::to_string(model.config().kind).c_str(),
              static_cast<long long>(model.parameter_count()), stride, threads, runs);
  std::printf("| map | crops | p50 ms | p90 ms | max ms |\n|---|---|---|---|---|\n");
  std::string out = "{\n  \"stride\": " + std::to_string(stride) + ",\n  \"maps\": [\n";
  for (int side : {256, 512}) {
    sp::Rng rng(7);
    sp::CampusConfig cc;
    cc.size = side;
    const sp::SemanticMap map = sp::generate_campus(sp::campus_layouts().front(), cc, rng).map;
    sp::InferenceConfig cfg;
    cfg.stride = stride;
    const std::size_t crops = sp::crop_origins(side, model.config().crop, stride).size();
    sp::predict_map(map, model, cfg);  // warm-up
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const sp::PriorMaps p = sp::predict_map(map, model, cfg);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (p.occupancy.size() != map.cells.size()) return 1;
    }
    std::printf("| %d x %d | %zu | %.1f | %.1f | %.1f |\n", side, side, crops * crops,
                quantile(ms, 0.5), quantile(ms, 0.9), quantile(ms, 1.0));
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%s    {\"side\": %d, \"crops\": %zu, \"p50_ms\": %.2f, \"p90_ms\": %.2f, "
                  "\"max_ms\": %.2f}",
                  side == 256 ? "" : ",\n", side, crops * crops, quantile(ms, 0.5),
                  quantile(ms, 0.9), quantile(ms, 1.0));
    out += buf;
  }
  out += "\n  ]\n}\n";
  if (!json.empty()) std::ofstream(json) << out;
  return 0;
}
