// Whole-map inference latency (issue 14 targets: p50 <= 1 s for a 256 x 256 map, three priors,
// on the 2-core CI machine; and the uncached part of /semantic/priors within 100 ms): a map of
// each side through predict_map with the shipped model (or an untrained ViT of the default size
// when none is shipped; the cost does not depend on the weights), p50 / p90 / max over the runs.
//
//   semantic_prior_inference_bench [--runs 20] [--stride 32] [--threads 2] [--sides 256,512]
//                                  [--map MAP.yaml] [--model FILE] [--compare] [--json out.json]
//
// By default it times the server's configuration (semantic_prior_component.cpp: the process
// settings of inference_process.hpp, the crops split over --threads workers, uniform crops
// shared). --compare times the speed-ups one by one against the original configuration
// (1 thread, 32 crops a call, every crop predicted), interleaved: every run times each variant
// once, starting with a different one each run, so load changes hit all alike. Each variant's
// priors are compared with the original's (largest difference: occupancy relative to
// max(value, the map's mean cell), stop and speed absolute). Maps: a synthetic campus
// (grid_blocks, seed 7) of each side, or --map's map for every side (tiled or cut).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harc/semantic_prior/campus.hpp"
#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/inference_process.hpp"
#include "harc/semantic_prior/random.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace sp = harc::semantic_prior;

namespace {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string one, five;
  f >> one >> five;
  return one + " " + five;
}

struct Variant {
  std::string name;
  sp::InferenceProcessSettings process;
  sp::InferenceConfig config;
};

std::vector<Variant> variants(int threads, bool compare) {
  auto cfg = [](int batch, int workers, bool share) {
    sp::InferenceConfig c;
    c.batch = batch;
    c.workers = workers;
    c.share_uniform_crops = share;
    return c;
  };
  const sp::InferenceProcessSettings one{};  // 1 libtorch and 1 OpenBLAS thread
  sp::InferenceProcessSettings both = one;
  both.intra_op_threads = both.blas_threads = threads;
  const sp::InferenceConfig server = sp::InferenceConfig{};
  if (!compare) {
    sp::InferenceConfig c = server;
    c.workers = threads;
    return {{"server configuration", one, c}};
  }
  const std::string t = std::to_string(threads);
  return {
      {"original: 1 thread, 32 crops a call", one, cfg(32, 1, false)},
      {"64 crops a call", one, cfg(64, 1, false)},
      {"64 a call, libtorch + OpenBLAS " + t + " threads", both, cfg(64, 1, false)},
      {"64 a call, crops over " + t + " workers", one, cfg(64, threads, false)},
      {"64 a call, uniform crops shared", one, cfg(64, 1, true)},
      {"64 a call, " + t + " workers, uniform shared", one, cfg(64, threads, true)},
      {"32 a call, " + t + " workers, uniform shared", one, cfg(32, threads, true)},
  };
}

sp::SemanticMap map_of_side(int side, const std::string& map_file) {
  if (map_file.empty()) {
    sp::Rng rng(7);
    sp::CampusConfig cc;
    cc.size = side;
    return sp::generate_campus(sp::campus_layouts().front(), cc, rng).map;
  }
  const sp::SemanticMap src = sp::read_semantic_map(map_file);
  sp::SemanticMap m = src;
  m.width = m.height = side;
  m.cells.clear();
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) m.cells.push_back(src.at(r % src.height, c % src.width));
  return m;
}

// CPU time of the whole process (every thread), ms: the work, which load does not inflate as
// it does wall time (a second worker adds no work, only a second core's share of it).
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double largest_difference(const sp::PriorMaps& got, const sp::PriorMaps& want) {
  const double floor = 1.0 / static_cast<double>(want.occupancy.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < want.occupancy.size(); ++i) {
    const double w = want.occupancy.values[i];
    worst = std::max(worst, std::abs(got.occupancy.values[i] - w) / std::max(std::abs(w), floor));
    worst =
        std::max(worst, std::abs(static_cast<double>(got.stop.values[i]) - want.stop.values[i]));
    worst =
        std::max(worst, std::abs(static_cast<double>(got.speed.values[i]) - want.speed.values[i]));
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 20, stride = 32, threads = sp::kDefaultInferenceThreads;
  bool compare = false;
  std::vector<int> sides{256, 512};
  std::string json, map_file, model_path = std::string(HARC_SEMANTIC_PRIOR_MODEL_DIR) + "/model.pt";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--compare") {
      compare = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "semantic_prior_inference_bench: %s needs a value\n", a.c_str());
      return 2;
    }
    const char* v = argv[++i];
    if (a == "--runs") runs = std::atoi(v);
    else if (a == "--stride") stride = std::atoi(v);
    else if (a == "--threads") threads = std::atoi(v);
    else if (a == "--model") model_path = v;
    else if (a == "--map") map_file = v;
    else if (a == "--json") json = v;
    else if (a == "--sides") {
      sides.clear();
      std::stringstream ss(v);
      for (std::string s; std::getline(ss, s, ',');) sides.push_back(std::atoi(s.c_str()));
    } else {
      std::fprintf(stderr, "semantic_prior_inference_bench: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (runs < 1 || threads < 1 || threads > sp::kMaxInferenceWorkers || stride < 1) {
    std::fprintf(stderr, "semantic_prior_inference_bench: bad --runs, --threads or --stride\n");
    return 2;
  }
  const bool shipped = std::filesystem::exists(model_path);
  const sp::PriorModel model =
      shipped ? sp::PriorModel::load(model_path) : sp::PriorModel(sp::ModelConfig{}, 1);
  std::printf("model: %s (%s, %lld parameters), stride %d, %d runs, load average %s\n",
              shipped ? model_path.c_str() : "untrained default ViT",
              sp::to_string(model.config().kind).c_str(),
              static_cast<long long>(model.parameter_count()), stride, runs,
              load_average().c_str());
  const std::vector<Variant> vs = variants(threads, compare);
  std::atomic<long> predicted{0};
  const sp::CropPredictor predict = [&](const sp::CropBatch& b) {
    predicted += b.n;
    return model.predict(b);
  };
  std::string out = "{\n  \"stride\": " + std::to_string(stride) + ",\n  \"maps\": [\n";
  for (int side : sides) {
    const sp::SemanticMap map = map_of_side(side, map_file);
    const std::size_t crops = sp::crop_origins(side, model.config().crop, stride).size();
    std::vector<std::vector<double>> ms(vs.size()), cpu_ms(vs.size());
    std::vector<long> crops_predicted(vs.size());
    std::vector<double> difference(vs.size(), 0.0);
    sp::PriorMaps reference;
    auto time_variant = [&](std::size_t v, bool record) {
      sp::apply_inference_process_settings(vs[v].process);
      sp::InferenceConfig cfg = vs[v].config;
      cfg.crop = model.config().crop;
      cfg.stride = stride;
      predicted = 0;
      const double cpu0 = process_cpu_ms();
      const auto t0 = std::chrono::steady_clock::now();
      const sp::PriorMaps p = sp::predict_map(map, predict, cfg);
      const double t =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = process_cpu_ms() - cpu0;
      if (!record) {  // warm-up: the priors to compare with
        crops_predicted[v] = predicted;
        if (v == 0) reference = p;
        difference[v] = largest_difference(p, reference);
        return;
      }
      ms[v].push_back(t);
      cpu_ms[v].push_back(cpu);
    };
    for (std::size_t v = 0; v < vs.size(); ++v) time_variant(v, false);
    for (int r = 0; r < runs; ++r)
      for (std::size_t k = 0; k < vs.size(); ++k) time_variant((k + r) % vs.size(), true);
    std::printf("\n%d x %d map, %zu crops, load average after: %s\n", side, side, crops * crops,
                load_average().c_str());
    std::printf(
        "| variant | crops predicted | p50 ms | p90 ms | max ms | CPU p50 ms | largest "
        "difference |\n|---|---|---|---|---|---|---|\n");
    for (std::size_t v = 0; v < vs.size(); ++v) {
      std::printf("| %s | %ld | %.1f | %.1f | %.1f | %.1f | %.2g |\n", vs[v].name.c_str(),
                  crops_predicted[v], quantile(ms[v], 0.5), quantile(ms[v], 0.9),
                  quantile(ms[v], 1.0), quantile(cpu_ms[v], 0.5), difference[v]);
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "%s    {\"side\": %d, \"variant\": \"%s\", \"crops\": %zu, \"predicted\": %ld, "
                    "\"p50_ms\": %.2f, \"p90_ms\": %.2f, \"max_ms\": %.2f, \"cpu_p50_ms\": %.2f, "
                    "\"difference\": %.3g}",
                    out.back() == '\n' ? "" : ",\n", side, vs[v].name.c_str(), crops * crops,
                    crops_predicted[v], quantile(ms[v], 0.5), quantile(ms[v], 0.9),
                    quantile(ms[v], 1.0), quantile(cpu_ms[v], 0.5), difference[v]);
      out += buf;
    }
    std::fflush(stdout);
  }
  out += "\n  ]\n}\n";
  if (!json.empty()) std::ofstream(json) << out;
  return 0;
}
