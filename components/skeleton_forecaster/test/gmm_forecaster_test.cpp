#include "harc/skeleton/gmm_forecaster.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "harc/skeleton/error.hpp"
#include "harc/skeleton/evaluation.hpp"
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
  std::stringstream buf;
  m->write(buf);
  const std::string bytes = buf.str();
  std::istringstream in(bytes);
  const auto r = GmmForecaster::read(in);
  const Pose* h = data().test.history(data().test.windows[0]);
  const Forecast a = m->predict(h), b = r->predict(h);
  for (int k = 0; k < kHorizon; ++k)
    EXPECT_LT((a.mean[k] - b.mean[k]).cwiseAbs().maxCoeff(), 1e-3);  // float32 covariances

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
  v2[8] = 2;  // version field follows the 8-byte magic
  fails_with(v2, "version 2");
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
