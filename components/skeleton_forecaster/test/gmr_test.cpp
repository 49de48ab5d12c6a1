#include "harc/skeleton/gmr.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>

#include "harc/skeleton/error.hpp"

using namespace harc::skeleton;

namespace {
double gauss2(const Eigen::Vector2d& x, const Eigen::Vector2d& mu, const Eigen::Matrix2d& S) {
  const Eigen::Vector2d d = x - mu;
  return std::exp(-0.5 * d.dot(S.inverse() * d)) / (2 * M_PI * std::sqrt(S.determinant()));
}
}  // namespace

// Two components over [x_I (2-D); x_O (1-D)]: the GMR output is compared with the closed form
// written out by hand (h_k from the input marginals, m_k from the partitioned covariances).
TEST(Gmr, MatchesTheClosedFormOnATwoComponentMixture) {
  Gmm g;
  g.weights = {0.3, 0.7};
  Eigen::VectorXd m1(3), m2(3);
  m1 << 0, 0, 1;
  m2 << 2, 1, -1;
  g.means = {m1, m2};
  Eigen::MatrixXd S1(3, 3), S2(3, 3);
  S1 << 1.0, 0.2, 0.5, 0.2, 0.8, -0.3, 0.5, -0.3, 1.5;
  S2 << 0.6, -0.1, 0.2, -0.1, 1.2, 0.4, 0.2, 0.4, 0.9;
  g.covs = {S1, S2};
  const Gmr gmr(g, 2);
  for (const Eigen::Vector2d& x :
       {Eigen::Vector2d(0.5, 0.2), Eigen::Vector2d(1.5, 1.1), Eigen::Vector2d(-1, 2)}) {
    double h[2], m[2];
    for (int k = 0; k < 2; ++k) {
      const Eigen::MatrixXd& S = g.covs[k];
      const Eigen::Matrix2d Sii = S.topLeftCorner(2, 2);
      const Eigen::RowVector2d Soi = S.block(2, 0, 1, 2);
      h[k] = g.weights[k] * gauss2(x, g.means[k].head(2), Sii);
      m[k] = g.means[k](2) + (Soi * Sii.inverse() * (x - g.means[k].head<2>()))(0);
      const double s_cond = S(2, 2) - (Soi * Sii.inverse() * Soi.transpose())(0);
      EXPECT_NEAR(gmr.conditional_cov(k)(0, 0), s_cond, 1e-12);
    }
    const double hs = h[0] + h[1];
    const double expected = (h[0] * m[0] + h[1] * m[1]) / hs;
    Eigen::VectorXd resp;
    const Eigen::VectorXd y = gmr.predict(x, &resp);
    EXPECT_NEAR(y(0), expected, 1e-12);
    EXPECT_NEAR(resp(0), h[0] / hs, 1e-12);
    EXPECT_NEAR(resp.sum(), 1.0, 1e-12);
    EXPECT_NEAR(gmr.conditional_mean(1, x)(0), m[1], 1e-12);
  }
}

TEST(Gmr, RejectsABadSplit) {
  Gmm g;
  g.weights = {1.0};
  g.means = {Eigen::VectorXd::Zero(2)};
  g.covs = {Eigen::MatrixXd::Identity(2, 2)};
  EXPECT_THROW(Gmr(g, 0), SkeletonError);
  EXPECT_THROW(Gmr(g, 2), SkeletonError);
  g.covs[0](0, 0) = -1;
  EXPECT_THROW(Gmr(g, 1), SkeletonError);
}
