#include <gtest/gtest.h>

#include <cmath>

#include "harc/skeleton/error.hpp"
#include "harc/skeleton/forecaster.hpp"

using namespace harc::skeleton;

TEST(Baselines, ConstantVelocityIsExactOnUniformMotion) {
  std::vector<Pose> h(kObserved);
  const Pose v = Pose::Constant(0.01);
  for (int k = 0; k < kObserved; ++k) h[k] = Pose::Constant(1.0) + k * v;
  for (int span : {1, 3, 11}) {
    const Forecast f = ConstantVelocity(span).predict(h.data());
    ASSERT_EQ(f.mean.size(), static_cast<std::size_t>(kHorizon));
    EXPECT_LT((f.mean[59] - (h.back() + 60 * v)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(f.probabilities, std::vector<double>{1.0});
  }
  const Forecast z = ZeroVelocity().predict(h.data());
  EXPECT_EQ(z.mean[30], h.back());
  EXPECT_THROW(ConstantVelocity(0), SkeletonError);
  EXPECT_THROW(ConstantVelocity(12), SkeletonError);
}

TEST(Baselines, CheckHistoryNamesTheBadJoint) {
  std::vector<Pose> h(kObserved, Pose::Zero());
  EXPECT_NO_THROW(check_history(h.data()));
  h[4](kElbowR, 2) = std::nan("");
  try {
    check_history(h.data());
    FAIL();
  } catch (const SkeletonError& e) {
    EXPECT_NE(std::string(e.what()).find("ElbowRight"), std::string::npos);
  }
}

TEST(Baselines, DampedVelocitySmoothsTheStartAndDecaysTheVelocity) {
  std::vector<Pose> h(kObserved);
  const Pose v = Pose::Constant(0.01);
  for (int k = 0; k < kObserved; ++k)  // uniform motion plus alternating ±2 mm noise
    h[k] = Pose::Constant(1.0) + k * v + Pose::Constant(k % 2 ? 0.002 : -0.002);
  // τ = 0: holds the least-squares position of the last frame, not the noisy sample
  const Forecast z = DampedVelocity(12, 0.0).predict(h.data());
  const Pose clean_last = Pose::Constant(1.0) + 11 * v;
  EXPECT_LT((z.mean[0] - clean_last).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(z.mean[0], z.mean[59]);
  // τ = 10 frames: moves v·τ·(1 − e^(−k/τ)), i.e. less than constant velocity, and saturates
  const Forecast d = DampedVelocity(12, 10.0).predict(h.data());
  const double moved = (d.mean[59] - d.mean[0])(0, 0) + 0.01 * 10 * (1 - std::exp(-0.1));
  EXPECT_NEAR(moved, 0.01 * 10 * (1 - std::exp(-6.0)), 2e-3);  // slope error ≈ 1 %
  EXPECT_LT((d.mean[59] - clean_last)(0, 0), 60 * 0.01);
  // a very long τ approaches constant velocity
  const Forecast c = DampedVelocity(12, 1e6).predict(h.data());
  EXPECT_NEAR((c.mean[59] - clean_last)(0, 0), 60 * 0.01, 0.01);
  EXPECT_THROW(DampedVelocity(1, 5.0), SkeletonError);
  EXPECT_THROW(DampedVelocity(5, -1.0), SkeletonError);
}
