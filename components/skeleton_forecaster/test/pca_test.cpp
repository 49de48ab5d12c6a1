#include "harc/skeleton/pca.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "harc/skeleton/error.hpp"

using namespace harc::skeleton;

TEST(Pca, RecoversTheAxesOfAnElongatedCloud) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  const Eigen::Vector3d a = Eigen::Vector3d(1, 1, 0).normalized(), b = Eigen::Vector3d(0, 0, 1);
  Eigen::MatrixXd X(2000, 3);
  for (int i = 0; i < 2000; ++i)
    X.row(i) = (Eigen::Vector3d(5, -2, 1) + 3.0 * n(rng) * a + 1.0 * n(rng) * b +
                0.1 * n(rng) * a.cross(b))
                   .transpose();
  const Pca p = fit_pca(X, 2);
  EXPECT_NEAR(std::abs(p.components.col(0).dot(a)), 1.0, 1e-3);
  EXPECT_NEAR(std::abs(p.components.col(1).dot(b)), 1.0, 1e-2);
  EXPECT_NEAR(p.explained_variance(0), 9.0, 0.6);
  EXPECT_NEAR(p.explained_variance(1), 1.0, 0.1);
  EXPECT_NEAR((p.mean - Eigen::Vector3d(5, -2, 1)).norm(), 0.0, 0.2);
  EXPECT_GT(p.kept_fraction, 0.99);
  // projection then reconstruction loses only the third (tiny) direction
  const Eigen::VectorXd x = X.row(7).transpose();
  EXPECT_LT((p.reconstruct(p.project(x)) - x).norm(), 0.5);
}

TEST(Pca, RejectsBadInput) {
  EXPECT_THROW(fit_pca(Eigen::MatrixXd::Zero(1, 3), 1), SkeletonError);
  EXPECT_THROW(fit_pca(Eigen::MatrixXd::Zero(5, 3), 4), SkeletonError);
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(5, 3);
  X(2, 1) = std::nan("");
  EXPECT_THROW(fit_pca(X, 2), SkeletonError);
}
