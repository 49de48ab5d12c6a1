#include "harc/skeleton/gmm_forecaster.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "harc/skeleton/error.hpp"
#include "harc/skeleton/evaluation.hpp"
#include "harc/skeleton/gesture_forecaster.hpp"
#include "harc/skeleton/guarded_forecaster.hpp"
#include "harc/skeleton/knn.hpp"
#include "harc/skeleton/synthetic.hpp"

using namespace harc::skeleton;

namespace {
struct Small {
  Dataset train, test;
};
const Small& data() {
  static const Small s = [] {
    GeneratorConfig g;
    g.subjects = 8;
    g.sessions = 1;
    g.seconds_per_session = 40;
    const Split sp = split_by_subject(generate_dataset(g));
    std::vector<Sequence> tr = sp.train;
    tr.insert(tr.end(), sp.val.begin(), sp.val.end());
    return Small{make_dataset(tr, 2), make_dataset(sp.test, 5)};
  }();
  return s;
}
GmmForecasterConfig small_cfg(ClusterInit init) {
  GmmForecasterConfig c;
  c.clusters = 12;
  c.pose_components = 6;
  c.output_dct = 4;
  c.max_windows = 1200;
  c.em_iterations = 30;
  c.init = init;
  return c;
}
}  // namespace

TEST(GmmForecaster, LearnsTheTaskBetterThanConstantVelocity) {
  const auto m = GmmForecaster::train(data().train, small_cfg(ClusterInit::kDtwKMeans));
  const Forecast f = m->predict(data().test.history(data().test.windows[3]));
  ASSERT_EQ(f.mean.size(), static_cast<std::size_t>(kHorizon));
  ASSERT_EQ(f.hypotheses.size(), 3u);
  double sum = 0;
  for (std::size_t k = 0; k < f.probabilities.size(); ++k) {
    sum += f.probabilities[k];
    if (k > 0) {
      EXPECT_LE(f.probabilities[k], f.probabilities[k - 1]);
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  const double gmm = evaluate(*m, data().test).mean_mm;
  const double cv = evaluate(ConstantVelocity(3), data().test).mean_mm;
  EXPECT_LT(gmm, cv) << "gmm " << gmm << " mm, constant velocity " << cv << " mm";
}

TEST(GmmForecaster, ModelFileRoundTripsAndRejectsOtherFiles) {
  const auto m = GmmForecaster::train(data().train, small_cfg(ClusterInit::kKMeans));
  FamiliarityGuard g;
  g.enabled = true;
  g.full_trust = -1.5;
  g.no_trust = -4.0;
  g.fallback_span = 6;
  g.fallback_tau = 8.0;
  m->set_guard(g);
  std::stringstream buf;
  m->write(buf);
  const std::string bytes = buf.str();
  std::istringstream in(bytes);
  const auto r = GmmForecaster::read(in);
  const Pose* h = data().test.history(data().test.windows[0]);
  const Forecast a = m->predict(h), b = r->predict(h);
  for (int k = 0; k < kHorizon; ++k)
    EXPECT_LT((a.mean[k] - b.mean[k]).cwiseAbs().maxCoeff(), 1e-3);  // float32 covariances
  EXPECT_TRUE(r->guard().enabled);
  EXPECT_EQ(r->guard().full_trust, -1.5);
  EXPECT_EQ(r->guard().no_trust, -4.0);
  EXPECT_EQ(r->guard().fallback_span, 6);
  EXPECT_EQ(r->guard().fallback_tau, 8.0);

  auto fails_with = [](std::string text, const std::string& needle) {
    std::istringstream s(text);
    try {
      GmmForecaster::read(s, "m.bin");
    } catch (const SkeletonError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "no error for " << needle;
  };
  std::string v2 = bytes;
  v2[8] = 4;  // version field follows the 8-byte magic
  fails_with(v2, "version 4");
  std::string other = bytes;
  other[0] = 'X';
  fails_with(other, "bad magic");
  std::string layout = bytes;
  layout.replace(layout.find("kinect_v2_25"), 12, "azure_k4a_32");
  fails_with(layout, "layout 'azure_k4a_32'");
  fails_with(bytes.substr(0, bytes.size() / 2), "truncated");
}

TEST(GmmForecaster, RejectsEmptyOrTooSmallTrainingSets) {
  Dataset empty;
  EXPECT_THROW(GmmForecaster::train(empty, small_cfg(ClusterInit::kKMeans)), SkeletonError);
  GmmForecasterConfig c = small_cfg(ClusterInit::kKMeans);
  c.clusters = 5000;
  c.max_windows = 6000;
  c.hypotheses = 3;
  EXPECT_THROW(GmmForecaster::train(data().train, c), SkeletonError);
  c = small_cfg(ClusterInit::kKMeans);
  c.output_dct = 0;
  EXPECT_THROW(GmmForecaster::train(data().train, c), SkeletonError);
}

TEST(KnnForecaster, OneNeighbourOfATrainingWindowIsItsOwnFutureAndKAveragesThem) {
  std::shared_ptr<const GmmForecaster> m =
      GmmForecaster::train(data().train, small_cfg(ClusterInit::kKMeans));
  Dataset few = data().train;
  few.windows.resize(50);
  KnnForecaster knn(m, few, 1);
  EXPECT_EQ(knn.stored(), 50);
  const Pose* h = few.history(few.windows[17]);
  const auto own = m->decode(h[kObserved - 1], m->output_features(h[kObserved - 1], h + kObserved));
  const Forecast f = knn.predict(h);
  for (int k = 0; k < kHorizon; ++k) EXPECT_LT((f.mean[k] - own[k]).cwiseAbs().maxCoeff(), 1e-9);
  knn.set_k(50);  // every stored window: the mean of all futures, decoded from this pose
  Eigen::VectorXd mean_y =
      Eigen::VectorXd::Zero(m->output_features(h[kObserved - 1], h + kObserved).size());
  for (const auto& w : few.windows) {
    const Pose* hw = few.history(w);
    mean_y += m->output_features(hw[kObserved - 1], hw + kObserved) / 50.0;
  }
  const auto all = m->decode(h[kObserved - 1], mean_y);
  const Forecast g = knn.predict(h);
  for (int k = 0; k < kHorizon; ++k) EXPECT_LT((g.mean[k] - all[k]).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_THROW(knn.set_k(0), SkeletonError);
  // novelty: a stored window is at distance 0 from itself; a person lying on their side is far
  knn.set_k(1);
  EXPECT_LT(knn.neighbour_distance(h), 1e-6);
  std::vector<Pose> side(h, h + kObserved);
  for (Pose& p : side) p = Pose(p * Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitY()).matrix());
  EXPECT_GT(knn.neighbour_distance(side.data()), 1.0);
}

TEST(Evaluation, SeparationAucCountsOrderedPairsAndHalfTies) {
  EXPECT_DOUBLE_EQ(separation_auc({3, 4}, {1, 2}), 1.0);
  EXPECT_DOUBLE_EQ(separation_auc({1, 2}, {3, 4}), 0.0);
  EXPECT_DOUBLE_EQ(separation_auc({2}, {1, 2, 3}), 0.5);  // 1 win, 1 tie, 1 loss
  EXPECT_DOUBLE_EQ(separation_auc({1, 3}, {2, 2}), 0.5);
  EXPECT_THROW(separation_auc({}, {1}), SkeletonError);
}

TEST(GuardedForecaster, TrustsFamiliarInputAndFallsBackOnUnfamiliarInput) {
  auto trained = GmmForecaster::train(data().train, small_cfg(ClusterInit::kKMeans));
  EXPECT_THROW(GuardedForecaster(std::shared_ptr<const GmmForecaster>(
                   GmmForecaster::train(data().train, small_cfg(ClusterInit::kKMeans)))),
               SkeletonError);  // no guard calibrated
  trained->set_guard(calibrate_guard(*trained, data().test, 5, 10.0, 0.02, 1.0));
  std::shared_ptr<const GmmForecaster> m(std::move(trained));
  const GuardedForecaster guarded(m);
  int trusted = 0;
  for (const auto& w : data().test.windows)
    trusted += guarded.trust(m->familiarity(data().test.history(w))) == 1.0;
  EXPECT_GT(trusted, 0.95 * data().test.windows.size());  // ~98 % by construction
  // unfamiliar: the person lies on its side (pose rotated 90° about the forward axis) and moves
  std::vector<Pose> odd(kObserved + kHorizon);
  const Pose* h = data().test.history(data().test.windows[5]);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  for (int k = 0; k < kObserved; ++k) odd[k] = h[k] * R.transpose() + Pose::Constant(0.02 * k);
  const double fam = m->familiarity(odd.data());
  EXPECT_LT(fam, m->guard().no_trust);
  const Forecast f = guarded.predict(odd.data());
  const Forecast fb = DampedVelocity(5, 10.0).predict(odd.data());
  ASSERT_EQ(f.hypotheses.size(), 4u);  // the GMM's 3 + the fallback
  EXPECT_DOUBLE_EQ(f.probabilities[0], 1.0);
  EXPECT_EQ(f.hypotheses[0][59], fb.mean[59]);
  EXPECT_LT((f.mean[59] - fb.mean[59]).cwiseAbs().maxCoeff(), 1e-12);
  // familiar input: the GMM's forecast and hypotheses, fallback at probability 0, last
  const Pose* good = data().test.history(data().test.windows[0]);
  ASSERT_EQ(guarded.trust(m->familiarity(good)), 1.0);
  const Forecast g = guarded.predict(good), plain = m->predict(good);
  EXPECT_EQ(g.mean[30], plain.mean[30]);
  EXPECT_EQ(g.probabilities.back(), 0.0);
  double sum = 0;
  for (std::size_t k = 0; k < g.probabilities.size(); ++k) {
    sum += g.probabilities[k];
    if (k) {
      EXPECT_LE(g.probabilities[k], g.probabilities[k - 1]);
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(Evaluation, MixtureNllRewardsProbabilityOnTheRightHypothesisAndCisCoverTheMean) {
  // an oracle that knows the truth puts it as hypothesis 2 with probability p
  struct Oracle final : Forecaster {
    const Dataset* d;
    double p;
    mutable std::size_t next = 0;
    std::string name() const override { return "oracle"; }
    Forecast predict(const Pose* history) const override {
      const WindowRef& w = d->windows[next++];
      std::vector<Pose> truth(kHorizon), wrong(kHorizon, history[kObserved - 1]);
      for (int k = 0; k < kHorizon; ++k) truth[k] = d->future_frame(w, k).position;
      Forecast f;
      f.mean = truth;
      f.hypotheses = {wrong, truth};
      f.probabilities = {1 - p, p};
      return f;
    }
  };
  const Dataset& d = data().test;
  const std::vector<double> sigma(kHorizon, 0.05);
  Oracle sure, unsure;
  sure.d = unsure.d = &d;
  sure.p = 0.9;
  unsure.p = 0.1;
  std::vector<WindowScore> ws;
  const MethodSummary a = evaluate(sure, d, 1, &sigma, &ws), b = evaluate(unsure, d, 1, &sigma);
  EXPECT_LT(a.nll, b.nll);
  EXPECT_NEAR(a.best_of_k_mm, 0.0, 1e-9);
  ASSERT_EQ(ws.size(), static_cast<std::size_t>(a.windows));
  const MethodSummary z = evaluate(ZeroVelocity(), d, 1, nullptr, &ws);
  const GroupResult g = summarise(ws, d, [](int) { return true; });
  EXPECT_NEAR(g.mean_mm, z.mean_mm, 1e-9);
  EXPECT_LE(g.ci_lo_mm, g.mean_mm);
  EXPECT_GE(g.ci_hi_mm, g.mean_mm);
  EXPECT_LT(g.ci_lo_mm, g.ci_hi_mm);  // two test subjects differ
  const GroupResult none = summarise(ws, d, [](int) { return false; });
  EXPECT_EQ(none.windows, 0);
}

TEST(KnnForecaster, ModelFileRoundTripsWithItsCodecAndGuard) {
  auto trained = GmmForecaster::train(data().train, small_cfg(ClusterInit::kKMeans));
  trained->set_guard(calibrate_guard(*trained, data().test, 5, 0.0));
  Dataset few = data().train;
  few.windows.resize(300);
  KnnForecaster knn(std::shared_ptr<const GmmForecaster>(std::move(trained)), few, 7);
  std::stringstream buf;
  knn.write(buf);
  const std::string bytes = buf.str();
  std::istringstream in(bytes);
  std::shared_ptr<const KnnForecaster> r = KnnForecaster::read(in, "k.bin");
  EXPECT_EQ(r->k(), 7);
  EXPECT_EQ(r->stored(), 300);
  EXPECT_TRUE(r->codec()->guard().enabled);
  const Pose* h = data().test.history(data().test.windows[2]);
  const Forecast a = knn.predict(h), b = r->predict(h);
  for (int k = 0; k < kHorizon; ++k)
    EXPECT_LT((a.mean[k] - b.mean[k]).cwiseAbs().maxCoeff(), 1e-4);  // float32 storage
  const Forecast g = GuardedForecaster(r).predict(h);
  EXPECT_EQ(g.hypotheses.size(), 2u);  // the lookup + the fallback
  std::istringstream cut(bytes.substr(0, bytes.size() - 100));
  EXPECT_THROW(KnnForecaster::read(cut, "k.bin"), SkeletonError);
  std::istringstream gmm_only(bytes.substr(0, bytes.find("HARCKNNF")));
  EXPECT_THROW(KnnForecaster::read(gmm_only, "k.bin"), SkeletonError);
}

TEST(GmmForecaster, BodyCentredFeaturesIgnoreTheCameraYaw) {
  GmmForecasterConfig c = small_cfg(ClusterInit::kKMeans);
  ASSERT_TRUE(c.canonical_yaw);
  const auto m = GmmForecaster::train(data().train, c);
  const Pose* h = data().test.history(data().test.windows[4]);
  Eigen::Matrix3d R;  // the whole scene seen by a camera turned 40° and shifted
  const double a = 40 * M_PI / 180;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  const Eigen::RowVector3d shift(0.7, -0.3, 0.0);
  std::vector<Pose> turned(kObserved);
  for (int k = 0; k < kObserved; ++k) turned[k] = (h[k] * R.transpose()).rowwise() + shift;
  EXPECT_LT((m->input_features(h) - m->input_features(turned.data())).cwiseAbs().maxCoeff(), 1e-9);
  const Forecast f = m->predict(h), g = m->predict(turned.data());
  for (int k = 0; k < kHorizon; k += 7) {
    const Pose expect = (f.mean[k] * R.transpose()).rowwise() + shift;
    EXPECT_LT((g.mean[k] - expect).cwiseAbs().maxCoeff(), 1e-9);
  }
  c.canonical_yaw = false;  // without it the features see the turn
  const auto plain = GmmForecaster::train(data().train, c);
  EXPECT_GT((plain->input_features(h) - plain->input_features(turned.data())).norm(), 1e-3);
}

// Item 2 of issue 19: gestures cut by hand speed, DTW-clustered, one GMM/GMR per cluster.
TEST(GestureForecaster, ClustersGesturesAndForecastsBetterThanConstantVelocity) {
  const std::shared_ptr<const GmmForecaster> codec =
      GmmForecaster::train(data().train, small_cfg(ClusterInit::kKMeans));
  GestureForecasterConfig cfg;
  cfg.clusters = 4;
  cfg.components_per_cluster = 4;
  cfg.max_gestures = 300;
  cfg.em_iterations = 30;
  GestureTrainReport rep;
  const auto m = GestureForecaster::train(codec, data().train, cfg, &rep);
  EXPECT_GT(rep.gestures, 20);
  EXPECT_GT(rep.mean_gesture_s, 0.3);
  ASSERT_EQ(rep.windows_per_cluster.size(), 4u);
  EXPECT_GE(m->clusters(), 2);
  const Forecast f = m->predict(data().test.history(data().test.windows[3]));
  ASSERT_EQ(f.mean.size(), static_cast<std::size_t>(kHorizon));
  ASSERT_EQ(f.hypotheses.size(), static_cast<std::size_t>(std::min(3, m->clusters())));
  double sum = 0;
  for (std::size_t k = 0; k < f.probabilities.size(); ++k) {
    sum += f.probabilities[k];
    if (k > 0) {
      EXPECT_LE(f.probabilities[k], f.probabilities[k - 1]);
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  const double gesture = evaluate(*m, data().test).mean_mm;
  const double cv = evaluate(ConstantVelocity(3), data().test).mean_mm;
  EXPECT_LT(gesture, cv) << "gesture " << gesture << " mm, constant velocity " << cv << " mm";
  cfg.band_fraction = 0;
  EXPECT_THROW(GestureForecaster::train(codec, data().train, cfg), SkeletonError);
}
