// skeleton_evaluate: every method on the held-out test subjects, one table (thesis Table 5.1
// layout plus a subject-bootstrap 95 % CI, horizon points, best-of-K, mixture NLL,
// top-hypothesis rate and inference time), then per test-subject group (seated/standing ×
// handedness) and per workcell with CIs.
// Every tuned baseline is tuned on the validation subjects only: constant-velocity span,
// damped velocity (span × τ), kNN k. The NLL's σ_t is zero velocity's validation RMS error.
//   skeleton_evaluate --gmm models/gmm_default.bin [--dct-mlp FILE] [--knn 1] [--default 1]
//                     [--gesture 1] [--gesture-clusters 8] [--band-fraction 0.3]
//                     [--ood-preset workcell|thesis] [--ood-only 1] [--knn-k 40] [--every 3]
//                     [data options]
// --ood-only 1 prints only the out-of-distribution detection table (AUC and flag rates of the
// GMM familiarity and the kNN neighbour distance); --knn-k fixes k instead of tuning it.
// --gesture 1 trains the gesture-clustered GMM/GMR (gesture_forecaster.hpp, thesis §5.3.1 at
// full strength) on the training subjects with the --gmm model's features and scores it.
// --default 1 adds the row "default": kDefaultMethod with the committed model, built exactly
// as the skeleton_forecaster component builds it. --ood-preset P scores every method a second
// time on the test subjects of generator preset P (motion the models were not trained on).
#include <harc/base/data_path.hpp>

#include <algorithm>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "cli.hpp"
#include "harc/skeleton/error.hpp"
#include "harc/skeleton/evaluation.hpp"
#include "harc/skeleton/forecaster_factory.hpp"
#include "harc/skeleton/gesture_forecaster.hpp"
#include "harc/skeleton/guarded_forecaster.hpp"
#include "harc/skeleton/knn.hpp"

// The committed models, under the data root (harc::data_path).
#define HARC_SKELETON_MODEL_DIR "components/skeleton_forecaster/models"

using namespace harc::skeleton;

namespace {

struct Method {
  std::string label;
  std::shared_ptr<const Forecaster> f;
};

// Group label of a sequence: "seated/standing, right/left-handed" for synthetic subjects.
std::string group_of(const GeneratorConfig* g, const Sequence& s) {
  if (!g || s.subject.size() < 2 || s.subject[0] != 'S' ||
      s.subject.find_first_not_of("0123456789", 1) != std::string::npos)
    return "all";
  const SubjectProfile p = sample_subject(*g, std::stoi(s.subject.substr(1)));
  return std::string(p.seated ? "seated" : "standing") + (p.left_handed ? " L" : " R");
}

void score(const std::vector<Method>& methods, const Dataset& test, int every,
           const std::vector<double>& sigma, const GeneratorConfig* gen, const std::string& title,
           std::ostream& out) {
  std::vector<MethodSummary> rows;
  std::vector<std::vector<WindowScore>> all(methods.size());
  for (std::size_t m = 0; m < methods.size(); ++m) {
    rows.push_back(evaluate(*methods[m].f, test, every, &sigma, &all[m]));
    rows.back().method = methods[m].label;
    const GroupResult g = summarise(all[m], test, [](int) { return true; });
    rows.back().ci_lo_mm = g.ci_lo_mm;
    rows.back().ci_hi_mm = g.ci_hi_mm;
    std::cerr << "scored " << methods[m].label << ": " << rows.back().mean_mm << " mm\n";
  }
  out << "\n### " << title << "\n\n" << format_table(rows);
  // per group and per workcell
  std::map<std::string, std::vector<int>> groups;
  for (std::size_t s = 0; s < test.sequences.size(); ++s) {
    groups["group " + group_of(gen, test.sequences[s])].push_back(static_cast<int>(s));
    if (!test.sequences[s].workcell.empty())
      groups["workcell " + test.sequences[s].workcell].push_back(static_cast<int>(s));
  }
  out << "\nMPJPE mm [95 % subject-bootstrap CI] per test-subject group / workcell:\n\n| method |";
  for (const auto& [name, seqs] : groups) out << ' ' << name << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < groups.size(); ++i) out << "---|";
  out << "\n";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    out << "| " << methods[m].label << " |";
    for (const auto& [name, seqs] : groups) {
      const GroupResult g = summarise(all[m], test, [&](int s) {
        return std::find(seqs.begin(), seqs.end(), s) != seqs.end();
      });
      char buf[96];
      std::snprintf(buf, sizeof buf, " %.1f [%.1f, %.1f] (%d subj.) |", g.mean_mm, g.ci_lo_mm,
                    g.ci_hi_mm, g.subjects);
      out << buf;
    }
    out << "\n";
  }
}

// How well each novelty score tells the other generator's windows from the test windows of
// this one (AUC), and what a threshold at the validation windows' 98 % quantile flags.
std::string ood_detection(const GmmForecaster& gmm, const KnnForecaster* knn, const Dataset& val,
                          const Dataset& test, const Dataset& ood, int every) {
  struct Score {
    std::string name;
    std::function<double(const Pose*)> f;  // higher = more novel
  };
  std::vector<Score> scores{{"GMM unfamiliarity −log p(x_I)/d_I (the guard's)",
                             [&](const Pose* h) { return -gmm.familiarity(h); }}};
  if (knn)
    scores.push_back({"kNN neighbour distance (k " + std::to_string(knn->k()) + ")",
                      [knn](const Pose* h) { return knn->neighbour_distance(h); }});
  auto collect = [](const Dataset& d, const Score& sc, int step) {
    std::vector<double> v;
    for (std::size_t i = 0; i < d.windows.size(); i += static_cast<std::size_t>(step))
      v.push_back(sc.f(d.history(d.windows[i])));
    return v;
  };
  std::ostringstream o;
  o << "\nOut-of-distribution detection (positives: the other generator's test windows; "
       "negatives: this generator's test windows; threshold: 98 % quantile on validation):\n\n"
       "| score | AUC | other generator flagged | test flagged |\n|---|---|---|---|\n";
  for (const Score& sc : scores) {
    const std::vector<double> v = collect(val, sc, 2), t = collect(test, sc, every),
                              x = collect(ood, sc, every);
    const double thr = quantile(v, 0.98);
    auto frac = [thr](const std::vector<double>& s) {
      return 100.0 *
             static_cast<double>(
                 std::count_if(s.begin(), s.end(), [thr](double y) { return y > thr; })) /
             static_cast<double>(s.size());
    };
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.1f %% | %.1f %% |\n", sc.name.c_str(),
                  separation_auc(x, t), frac(x), frac(t));
    o << buf;
  }
  return o.str();
}

}  // namespace

static int run(const cli::Args& a) {
  a.only(
      std::string(
          "gmm,dct-mlp,knn,knn-stride,knn-k,ood-only,gesture,gesture-clusters,gesture-components,"
          "band-fraction,default,ood-preset,every,out,threads,stride,") +
      cli::kDataOptions);
  if (a.has("help")) {
    std::cout << "usage: skeleton_evaluate [--gmm FILE] [--dct-mlp FILE] [--knn 1] [--default 1] "
                 "[--knn-k 40] [--ood-only 1] [--gesture 1] [--gesture-clusters 8] "
                 "[--gesture-components 6] [--band-fraction 0.3] "
                 "[--ood-preset thesis|workcell] [--every 3] [--out table.md] [--threads 1] "
                 "[data options]\n";
    return 0;
  }
  const Split split = cli::load_split(a);
  const bool synthetic = !a.has("data") && !a.has("ha4m");
  const GeneratorConfig gen = cli::generator_config(a);
  const int stride = a.integer("stride", 1), every = a.integer("every", 3);
  const Dataset val = make_dataset(split.val.empty() ? split.train : split.val, 6);
  const Dataset test = make_dataset(split.test, stride);
  // good-faith tuning of the baselines on validation data
  int best_span = 1;
  double best = std::numeric_limits<double>::infinity();
  for (int span : {1, 2, 3, 5, 8, 11}) {
    const double e = evaluate(ConstantVelocity(span), val).mean_mm;
    std::cout << "constant velocity span " << span << ": validation MPJPE " << e << " mm\n";
    if (e < best) best = e, best_span = span;
  }
  std::string log;
  const DampedVelocity damped = tune_damped_velocity(val, 2, &log);
  std::cout << log << "damped velocity chosen: span " << damped.span() << ", tau " << damped.tau()
            << " frames\n";
  const std::vector<double> sigma = rms_per_horizon(ZeroVelocity(), val);

  std::vector<Method> methods;
  methods.push_back({"zero_velocity", std::make_shared<ZeroVelocity>()});
  methods.push_back({"constant_velocity (span " + std::to_string(best_span) + ")",
                     std::make_shared<ConstantVelocity>(best_span)});
  char dv[64];
  std::snprintf(dv, sizeof dv, "damped_velocity (span %d, τ %.0f)", damped.span(), damped.tau());
  methods.push_back({dv, std::make_shared<DampedVelocity>(damped)});
  std::shared_ptr<const GmmForecaster> gmm;
  std::shared_ptr<const KnnForecaster> knn_for_ood;
  if (a.has("gmm")) {
    gmm = GmmForecaster::load(a.str("gmm", ""));
    std::shared_ptr<KnnForecaster> knn;
    const bool want_gesture = a.integer("gesture", 0) != 0;
    const Dataset train = a.integer("knn", 0) || want_gesture
                              ? make_dataset(split.train, a.integer("knn-stride", 4))
                              : Dataset{};
    if (a.integer("knn", 0)) {
      knn = std::make_shared<KnnForecaster>(gmm, train, 1);
      int best_k = 1;
      double best_e = std::numeric_limits<double>::infinity();
      std::vector<int> ks{1, 5, 10, 20, 40, 80, 160, 320};
      if (a.has("knn-k")) ks = {a.integer("knn-k", 40)};  // fixed (e.g. the k chosen before)
      for (int k : ks) {
        knn->set_k(k);
        const double e = evaluate(*knn, val, 2).mean_mm;
        std::cout << "kNN k " << k << " (" << knn->stored()
                  << " training windows): validation MPJPE " << e << " mm\n";
        if (e < best_e) best_e = e, best_k = k;
      }
      knn->set_k(best_k);
      knn_for_ood = knn;
      methods.push_back({"knn (k " + std::to_string(best_k) + ")", knn});
    }
    methods.push_back({"gmm", gmm});
    if (want_gesture) {
      // clusters × components per cluster: given, or chosen on the validation subjects
      // (9 configurations, as the GMM's own ablation chose its settings on validation)
      std::vector<std::pair<int, int>> grid;
      if (a.has("gesture-clusters") || a.has("gesture-components"))
        grid.emplace_back(a.integer("gesture-clusters", 8), a.integer("gesture-components", 6));
      else
        for (int c : {4, 8, 16})
          for (int k : {6, 12, 25}) grid.emplace_back(c, k);
      std::shared_ptr<const GestureForecaster> g;
      GestureForecasterConfig chosen;
      double best_v = std::numeric_limits<double>::infinity();
      for (const auto& [clusters, components] : grid) {
        GestureForecasterConfig gc;
        gc.clusters = clusters;
        gc.components_per_cluster = components;
        gc.band_fraction = a.num("band-fraction", gc.band_fraction);
        GestureTrainReport rep;
        std::shared_ptr<const GestureForecaster> cand =
            GestureForecaster::train(gmm, train, gc, &rep);
        const double v = grid.size() > 1 ? evaluate(*cand, val, 2).mean_mm : 0.0;
        std::cout << "gesture forecaster " << clusters << " clusters × " << components
                  << " components: " << rep.gestures << " gestures (mean " << rep.mean_gesture_s
                  << " s), " << rep.gestures_clustered << " DTW-clustered (band "
                  << gc.band_fraction << " × length), windows per cluster";
        for (int n : rep.windows_per_cluster) std::cout << ' ' << n;
        std::cout << "; clustering " << rep.seconds_clustering << " s, EM " << rep.seconds_em
                  << " s; validation MPJPE " << v << " mm\n";
        if (v < best_v) best_v = v, g = cand, chosen = gc;
      }
      char label[96];
      std::snprintf(label, sizeof label, "gesture_gmm (%d × %d)", chosen.clusters,
                    chosen.components_per_cluster);
      methods.push_back({label, g});
    }
    if (gmm->guard().enabled)
      methods.push_back({"gmm_guarded", std::make_shared<GuardedForecaster>(gmm)});
    if (gmm->guard().enabled && knn)
      methods.push_back({"knn_guarded", std::make_shared<GuardedForecaster>(
                                            std::shared_ptr<const KnnForecaster>(knn))});
  } else if (a.integer("knn", 0) || a.integer("gesture", 0)) {
    throw SkeletonError("--knn 1 and --gesture 1 need --gmm FILE (they use the GMM's features)");
  }
  if (a.has("dct-mlp"))
    methods.push_back({"dct_mlp", std::shared_ptr<const Forecaster>(make_forecaster(
                                      "dct_mlp", a.str("dct-mlp", ""), a.integer("threads", 1)))});
  if (a.integer("default", 0))
    methods.push_back({"default", std::shared_ptr<const Forecaster>(make_forecaster(
                                      kDefaultMethod,
                                      default_model_path(kDefaultMethod,
                                                         harc::data_path(HARC_SKELETON_MODEL_DIR)),
                                      a.integer("threads", 1)))});

  std::ostringstream out;
  const bool ood_only = a.integer("ood-only", 0) != 0;  // only the OOD-detection table
  if (!ood_only)
    score(methods, test, every, sigma, synthetic ? &gen : nullptr,
          "test subjects (" + std::to_string(split.test.size()) + " sequences, every " +
              std::to_string(every) + "th window)",
          out);
  if (a.has("ood-preset")) {
    GeneratorConfig other = gen;
    other.preset = parse_preset(a.str("ood-preset", ""));
    const Dataset ood = make_dataset(split_by_subject(generate_dataset(other)).test, stride);
    if (!ood_only)
      score(methods, ood, every, sigma, &other,
            std::string("test subjects of the '") + to_string(other.preset) +
                "' generator (not trained on)",
            out);
    if (gmm) out << ood_detection(*gmm, knn_for_ood.get(), val, test, ood, every);
  }
  std::cout << out.str();
  if (a.has("out")) std::ofstream(a.str("out", "")) << out.str();
  return 0;
}

int main(int argc, char** argv) { return cli::guarded(run, argc, argv); }
