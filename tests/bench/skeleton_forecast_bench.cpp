// CI-sized latency benchmark of the skeleton forecasting methods, side by side in one run on
// the same held-out windows: per method the p50 / p99 / max of predict() in wall time and in
// thread CPU time (the CPU figure excludes preemption by other processes on a shared machine).
//   skeleton_forecast_bench [--iterations 2000] [--json out.json]
// Models: the committed defaults in components/skeleton_forecaster/models (a method whose
// model file is missing is reported as skipped, with the path).
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "harc/skeleton/evaluation.hpp"
#include "harc/skeleton/forecaster_factory.hpp"
#include "harc/skeleton/synthetic.hpp"

using namespace harc::skeleton;

namespace {
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
}  // namespace

int main(int argc, char** argv) {
  int iterations = 2000;
  std::string json;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--iterations")) iterations = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--json")) json = argv[i + 1];
  }
  GeneratorConfig g;
  g.seed = 7;
  g.subjects = 4;
  g.sessions = 1;
  g.seconds_per_session = 30;
  const Split sp = split_by_subject(generate_dataset(g));
  const Dataset test = make_dataset(sp.test, 1);
  const std::string dir = HARC_SKELETON_MODEL_DIR;
  struct M {
    std::string method, model;
  };
  const std::vector<M> methods{{"zero_velocity", ""},
                               {"constant_velocity", ""},
                               {"gmm", dir + "/gmm_default.bin"},
                               {"gmm_guarded", dir + "/gmm_default.bin"},
                               {"knn", dir + "/knn_default.bin"},
                               {"knn_guarded (default)", dir + "/knn_default.bin"},
                               {"dct_mlp", dir + "/dct_mlp_default.pt"}};
  std::string out = "{\n  \"iterations\": " + std::to_string(iterations) + ",\n  \"methods\": [\n";
  std::printf(
      "| method | p50 ms | p99 ms | max ms | CPU p50 ms | CPU p99 ms "
      "|\n|---|---|---|---|---|---|\n");
  bool first = true;
  for (const auto& m : methods) {
    if (!m.model.empty() && !std::filesystem::exists(m.model)) {
      std::printf("| %s | skipped: no model at %s |||||\n", m.method.c_str(), m.model.c_str());
      continue;
    }
    auto f = make_forecaster(m.method.substr(0, m.method.find(' ')), m.model, 1);
    for (int i = 0; i < 50; ++i)
      f->predict(test.history(
          test.windows[static_cast<std::size_t>(i) % test.windows.size()]));  // warm-up
    std::vector<double> wall, cpu;
    for (int i = 0; i < iterations; ++i) {
      const Pose* h =
          test.history(test.windows[static_cast<std::size_t>(i * 7) % test.windows.size()]);
      const double c0 = thread_cpu_ms();
      const auto t0 = std::chrono::steady_clock::now();
      const Forecast fc = f->predict(h);
      const auto t1 = std::chrono::steady_clock::now();
      cpu.push_back(thread_cpu_ms() - c0);
      wall.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      if (fc.mean.size() != static_cast<std::size_t>(kHorizon)) return 1;
    }
    const double p50 = quantile(wall, 0.5), p99 = quantile(wall, 0.99), mx = quantile(wall, 1.0);
    const double c50 = quantile(cpu, 0.5), c99 = quantile(cpu, 0.99);
    std::printf("| %s | %.4f | %.4f | %.3f | %.4f | %.4f |\n", m.method.c_str(), p50, p99, mx, c50,
                c99);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s    {\"method\": \"%s\", \"p50_ms\": %.5f, \"p99_ms\": %.5f, \"max_ms\": "
                  "%.4f, \"cpu_p50_ms\": %.5f, \"cpu_p99_ms\": %.5f}",
                  first ? "" : ",\n", m.method.c_str(), p50, p99, mx, c50, c99);
    out += buf;
    first = false;
  }
  out += "\n  ]\n}\n";
  if (!json.empty()) std::ofstream(json) << out;
  return 0;
}
