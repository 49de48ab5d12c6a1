// skeleton_train: trains the GMM/GMR forecaster or the DCT-MLP on the training subjects (the
// DCT-MLP keeps its best epoch on the validation subjects) and writes the model file.
//   skeleton_train --method gmm --out models/gmm_default.bin [data options] [GMM options]
//   skeleton_train --method dct_mlp --out models/dct_mlp_default.pt --curve curve.csv [...]
#include <chrono>
#include <fstream>
#include <iostream>

#include "common_options.hpp"
#include "harc/skeleton/error.hpp"
#include "harc/skeleton/evaluation.hpp"
#include "harc/skeleton/guarded_forecaster.hpp"
#include "harc/skeleton/knn.hpp"

using namespace harc::skeleton;

static int run(const cli::Args& a) {
  a.only(std::string("method,out,curve,stride,guard,guard-quantile,guard-depth,codec,knn-stride,") +
         cli::kDataOptions + "," + cli::kGmmOptions + "," + cli::kMlpOptions);
  if (!a.has("method") || !a.has("out") || a.has("help")) {
    std::cout
        << "usage: skeleton_train --method gmm|knn|dct_mlp --out FILE [--curve CSV] [--stride 2]\n"
           "  knn: --codec GMM_FILE (else a GMM is trained, as for --method gmm) --knn-stride 4 "
           "(k is chosen on the validation subjects)\n"
           "  data: --data DIR | --ha4m DIR | --seed --subjects --sessions --seconds\n"
           "  gmm: --pcs --clusters --input-dct --output-dct --reg --init random|kmeans|dtw_kmeans "
           "--band\n"
           "       --max-windows --hypotheses --em-iters --balance 0|1\n"
           "       --guard 1|0 --guard-quantile 0.02 --guard-depth 1 (familiarity guard, "
           "calibrated on the validation subjects)\n"
           "  dct_mlp: --blocks --epochs --batch --lr --threads --max-train-windows\n";
    return a.has("help") ? 0 : 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Split split = cli::load_split(a);
  const int stride = a.integer("stride", 2);
  const Dataset train = make_dataset(split.train, stride);
  std::cout << "training windows: " << train.windows.size() << " from " << split.train.size()
            << " sequences\n";
  const std::string method = a.str("method", "");
  auto train_gmm = [&] {
    GmmTrainReport rep;
    auto m = GmmForecaster::train(train, cli::gmm_config(a), &rep);
    if (a.integer("guard", 1) != 0) {
      if (split.val.empty()) throw SkeletonError("the familiarity guard needs validation subjects");
      const Dataset val = make_dataset(split.val, 6);
      const DampedVelocity fb = tune_damped_velocity(val, 2);
      const FamiliarityGuard g = calibrate_guard(
          *m, val, fb.span(), fb.tau(), a.num("guard-quantile", 0.02), a.num("guard-depth", 1.0));
      m->set_guard(g);
      std::cout << "guard: full trust at familiarity " << g.full_trust << ", none at " << g.no_trust
                << "; fallback damped velocity span " << g.fallback_span << " tau "
                << g.fallback_tau << " frames\n";
    }
    std::cout << "segments " << rep.segments << ", windows used " << rep.windows_used
              << ", PCA keeps " << 100 * rep.pca_kept_variance << " % of the variance\ninit "
              << rep.seconds_init << " s, EM " << rep.em_iterations << " iterations "
              << rep.seconds_em << " s, mean log-likelihood " << rep.mean_log_likelihood << "\n";
    return m;
  };
  if (method == "gmm") {
    train_gmm()->save(a.str("out", ""));
  } else if (method == "knn") {
    std::shared_ptr<const GmmForecaster> codec;
    if (a.has("codec")) codec = GmmForecaster::load(a.str("codec", ""));
    else codec = train_gmm();
    if (!codec->guard().enabled)
      throw SkeletonError("--codec model has no familiarity guard (train it with --guard 1)");
    const Dataset db = make_dataset(split.train, a.integer("knn-stride", 4));
    const Dataset val = make_dataset(split.val, 6);
    KnnForecaster knn(codec, db, 1);
    int best_k = 1;
    double best = 1e300;
    for (int k : {1, 5, 10, 20, 40, 80, 160, 320}) {
      knn.set_k(k);
      const double e = evaluate(knn, val, 2).mean_mm;
      std::cout << "kNN k " << k << " (" << knn.stored() << " windows): validation MPJPE " << e
                << " mm" << std::endl;
      if (e < best) best = e, best_k = k;
    }
    knn.set_k(best_k);
    knn.save(a.str("out", ""));
    std::cout << "kNN: k " << best_k << ", " << knn.stored() << " stored windows\n";
  } else if (method == "dct_mlp") {
    const Dataset val = make_dataset(split.val, stride);
    TrainCurve c;
    DctMlpConfig mc = cli::mlp_config(a);
    const auto start = std::chrono::steady_clock::now();
    mc.on_epoch = [&](int ep, double tr, double va) {
      std::cout << "epoch " << ep << ": train " << tr << " mm, val " << va << " mm, "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
                << " s" << std::endl;
    };
    auto m = DctMlpForecaster::train(train, val, mc, &c);
    m->save(a.str("out", ""));
    std::cout << "parameters " << c.parameters << ", best epoch " << c.best_epoch
              << "\nepoch,train_mpjpe_mm,val_mpjpe_mm,seconds\n";
    std::ofstream csv;
    if (a.has("curve")) csv.open(a.str("curve", ""));
    if (csv) csv << "epoch,train_mpjpe_mm,val_mpjpe_mm,seconds\n";
    for (std::size_t e = 0; e < c.val_mpjpe_mm.size(); ++e) {
      std::cout << e + 1 << "," << c.train_mpjpe_mm[e] << "," << c.val_mpjpe_mm[e] << ","
                << c.seconds[e] << "\n";
      if (csv)
        csv << e + 1 << "," << c.train_mpjpe_mm[e] << "," << c.val_mpjpe_mm[e] << ","
            << c.seconds[e] << "\n";
    }
  } else {
    throw SkeletonError("--method must be gmm, knn or dct_mlp, got '" + method + "'");
  }
  std::cout << "wrote " << a.str("out", "") << " in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n";
  return 0;
}

int main(int argc, char** argv) { return cli::guarded(run, argc, argv); }
