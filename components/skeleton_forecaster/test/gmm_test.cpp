#include "harc/skeleton/gmm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "harc/skeleton/error.hpp"

using namespace harc::skeleton;

namespace {
// Three well-separated 2-D Gaussians with different weights and covariances.
Eigen::MatrixXd three_blobs(std::mt19937_64& rng, std::vector<int>* truth) {
  const double w[] = {0.5, 0.3, 0.2};
  const Eigen::Vector2d mu[] = {{0, 0}, {6, 1}, {2, 7}};
  Eigen::Matrix2d L[3];
  L[0] << 1.0, 0, 0.5, 0.5;
  L[1] << 0.4, 0, 0, 1.2;
  L[2] << 0.8, 0, -0.6, 0.3;
  std::normal_distribution<double> n(0, 1);
  std::discrete_distribution<int> pick(w, w + 3);
  Eigen::MatrixXd X(3000, 2);
  for (int i = 0; i < 3000; ++i) {
    const int k = pick(rng);
    truth->push_back(k);
    X.row(i) = (mu[k] + L[k] * Eigen::Vector2d(n(rng), n(rng))).transpose();
  }
  return X;
}
}  // namespace

TEST(Gmm, EmWithKMeansInitRecoversAKnownMixture) {
  std::mt19937_64 rng(11);
  std::vector<int> truth;
  const Eigen::MatrixXd X = three_blobs(rng, &truth);
  EmConfig cfg;
  cfg.components = 3;
  cfg.reg = 1e-6;
  const EmResult r = fit_gmm(X, cfg);
  ASSERT_EQ(r.gmm.size(), 3);
  // match each true mean to the nearest fitted one
  const Eigen::Vector2d mu[] = {{0, 0}, {6, 1}, {2, 7}};
  const double w[] = {0.5, 0.3, 0.2};
  for (int t = 0; t < 3; ++t) {
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if ((r.gmm.means[k] - mu[t]).norm() < (r.gmm.means[best] - mu[t]).norm()) best = k;
    EXPECT_LT((r.gmm.means[best] - mu[t]).norm(), 0.15) << "component " << t;
    EXPECT_NEAR(r.gmm.weights[best], w[t], 0.03) << "component " << t;
  }
  EXPECT_TRUE(r.converged);
  double s = 0;
  for (double x : r.gmm.weights) s += x;
  EXPECT_NEAR(s, 1.0, 1e-12);
}

TEST(Gmm, CovarianceOfASingleGaussianMatchesTheSample) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd X(5000, 2);
  for (int i = 0; i < 5000; ++i) {
    const double a = n(rng), b = n(rng);
    X.row(i) << 2 * a, a + 0.5 * b;
  }
  EmConfig cfg;
  cfg.components = 1;
  cfg.reg = 0.0 + 1e-9;
  const EmResult r = fit_gmm(X, cfg);
  EXPECT_NEAR(r.gmm.covs[0](0, 0), 4.0, 0.2);
  EXPECT_NEAR(r.gmm.covs[0](0, 1), 2.0, 0.12);
  EXPECT_NEAR(r.gmm.covs[0](1, 1), 1.25, 0.08);
}

TEST(Gmm, RegularisationKeepsDegenerateDataPositiveDefinite) {
  Eigen::MatrixXd X(200, 3);
  for (int i = 0; i < 200; ++i) X.row(i) << i % 10, 2.0 * (i % 10), 0.0;  // rank 1
  EmConfig cfg;
  cfg.components = 4;
  cfg.reg = 1e-3;
  const EmResult r = fit_gmm(X, cfg);
  for (const auto& c : r.gmm.covs)
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues().minCoeff(), 0.0);
}

TEST(Gmm, KMeansSeparatesBlobs) {
  std::mt19937_64 rng(2);
  std::vector<int> truth;
  const Eigen::MatrixXd X = three_blobs(rng, &truth);
  const auto labels = kmeans(X, 3, 50, rng);
  // a clustering equal to the truth up to a permutation: same-label pairs agree
  int agree = 0, total = 0;
  for (int i = 0; i < 3000; i += 7)
    for (int j = i + 1; j < 3000; j += 13, ++total)
      agree += (labels[i] == labels[j]) == (truth[i] == truth[j]);
  EXPECT_GT(static_cast<double>(agree) / total, 0.97);
}

TEST(Gmm, RejectsEmptyOrTooSmallTrainingSets) {
  EmConfig cfg;
  cfg.components = 5;
  EXPECT_THROW(fit_gmm(Eigen::MatrixXd(0, 2), cfg), SkeletonError);
  EXPECT_THROW(fit_gmm(Eigen::MatrixXd::Random(3, 2), cfg), SkeletonError);
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(50, 2);
  X(3, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fit_gmm(X, cfg), SkeletonError);
  std::vector<int> wrong(10, 0);
  cfg.init = GmmInit::kLabels;
  EXPECT_THROW(fit_gmm(Eigen::MatrixXd::Random(50, 2), cfg, &wrong), SkeletonError);
}
