#pragma once
// GMM and DCT-MLP hyper-parameters from the command line (shared by trainer and ablation).
#include "cli.hpp"
#include "harc/skeleton/dct_mlp.hpp"
#include "harc/skeleton/gmm_forecaster.hpp"

namespace harc::skeleton::cli {

inline constexpr const char* kGmmOptions =
    "pcs,clusters,input-dct,output-dct,reg,init,band,max-windows,hypotheses,em-iters,balance,gmm-"
    "seed,canonical";
inline GmmForecasterConfig gmm_config(const Args& a) {
  GmmForecasterConfig c;
  c.pose_components = a.integer("pcs", c.pose_components);
  c.clusters = a.integer("clusters", c.clusters);
  c.input_dct = a.integer("input-dct", c.input_dct);
  c.output_dct = a.integer("output-dct", c.output_dct);
  c.reg = a.num("reg", c.reg);
  c.init = parse_cluster_init(a.str("init", to_string(c.init)));
  c.dtw_band = a.integer("band", c.dtw_band);
  c.max_windows = a.integer("max-windows", c.max_windows);
  c.hypotheses = a.integer("hypotheses", c.hypotheses);
  c.em_iterations = a.integer("em-iters", c.em_iterations);
  c.balance_segments = a.integer("balance", c.balance_segments ? 1 : 0) != 0;
  c.seed = static_cast<std::uint64_t>(a.integer("gmm-seed", 1));
  c.canonical_yaw = a.integer("canonical", c.canonical_yaw ? 1 : 0) != 0;
  return c;
}

inline constexpr const char* kMlpOptions =
    "blocks,epochs,batch,lr,threads,max-train-windows,mlp-seed";
inline DctMlpConfig mlp_config(const Args& a) {
  DctMlpConfig c;
  c.blocks = a.integer("blocks", c.blocks);
  c.epochs = a.integer("epochs", c.epochs);
  c.batch = a.integer("batch", c.batch);
  c.lr = a.num("lr", c.lr);
  c.threads = a.integer("threads", c.threads);
  c.max_train_windows = a.integer("max-train-windows", c.max_train_windows);
  c.seed = static_cast<std::uint64_t>(a.integer("mlp-seed", 1));
  return c;
}

}  // namespace harc::skeleton::cli
