// skeleton_ablation: the GMM/GMR hyper-parameters varied one at a time around the base
// configuration (command-line GMM options), each trained on the training subjects and
// scored on the validation subjects (the test subjects stay untouched for the final table).
//   skeleton_ablation [--every 3] [--only pcs,clusters,init,...] [GMM base options]
#include <chrono>
#include <iostream>
#include <sstream>

#include "common_options.hpp"
#include "harc/skeleton/evaluation.hpp"

using namespace harc::skeleton;

static int run(const cli::Args& a) {
  a.only(std::string("every,only,stride,") + cli::kDataOptions + "," + cli::kGmmOptions);
  const Split split = cli::load_split(a);
  const Dataset train = make_dataset(split.train, a.integer("stride", 2));
  const Dataset val = make_dataset(split.val, 1);
  const int every = a.integer("every", 3);
  const GmmForecasterConfig base = cli::gmm_config(a);
  const std::string only = a.str("only", "pcs,clusters,init,output_dct,input_dct,reg,balance");
  auto wanted = [&](const std::string& k) {
    return ("," + only + ",").find("," + k + ",") != std::string::npos;
  };
  std::vector<std::pair<std::string, GmmForecasterConfig>> variants{{"base", base}};
  auto add = [&](const std::string& label, auto mutate) {
    GmmForecasterConfig c = base;
    mutate(c);
    variants.emplace_back(label, c);
  };
  if (wanted("pcs"))
    for (int v : {5, 15}) add("pcs=" + std::to_string(v), [v](auto& c) { c.pose_components = v; });
  if (wanted("clusters"))
    for (int v : {25, 50, 150})
      add("clusters=" + std::to_string(v), [v](auto& c) {
        c.clusters = v;
        c.hypotheses = std::min(c.hypotheses, v);
      });
  if (wanted("init"))
    for (auto v : {ClusterInit::kRandom, ClusterInit::kKMeans, ClusterInit::kDtwKMeans})
      if (v != base.init) add(std::string("init=") + to_string(v), [v](auto& c) { c.init = v; });
  if (wanted("output_dct"))
    for (int v : {4, 8}) add("output_dct=" + std::to_string(v), [v](auto& c) { c.output_dct = v; });
  if (wanted("input_dct"))
    for (int v : {1, 3}) add("input_dct=" + std::to_string(v), [v](auto& c) { c.input_dct = v; });
  if (wanted("reg"))
    for (double v : {1e-4, 1e-2}) add("reg=" + std::to_string(v), [v](auto& c) { c.reg = v; });
  if (wanted("balance"))
    add(base.balance_segments ? "balance=off" : "balance=on",
        [](auto& c) { c.balance_segments = !c.balance_segments; });

  std::cout << "| variant | val MPJPE mm | @2 s | best-of-K | top = closest | p50 ms | p99 ms | "
               "train s |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [label, cfg] : variants) {
    const auto t0 = std::chrono::steady_clock::now();
    auto m = GmmForecaster::train(train, cfg);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const MethodSummary s = evaluate(*m, val, every);
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %.1f | %.1f | %.1f | %.0f %% | %.3f | %.3f | %.0f |\n",
                  label.c_str(), s.mean_mm, s.at_2s_mm, s.best_of_k_mm, 100 * s.top_is_closest,
                  s.p50_ms, s.p99_ms, secs);
    std::cout << buf << std::flush;
  }
  return 0;
}

int main(int argc, char** argv) { return cli::guarded(run, argc, argv); }
