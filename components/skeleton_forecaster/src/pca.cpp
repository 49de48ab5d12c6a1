#include "harc/skeleton/pca.hpp"

#include <Eigen/Eigenvalues>
#include <string>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {

Pca fit_pca(const Eigen::MatrixXd& X, int k) {
  const auto n = X.rows(), d = X.cols();
  if (n < 2) throw SkeletonError("PCA needs at least 2 samples, got " + std::to_string(n));
  if (k < 1 || k > d)
    throw SkeletonError("PCA: k = " + std::to_string(k) + " outside [1, " + std::to_string(d) +
                        "]");
  if (!X.allFinite()) throw SkeletonError("PCA: samples contain non-finite values");
  Pca p;
  p.mean = X.colwise().mean().transpose();
  const Eigen::MatrixXd C = X.rowwise() - p.mean.transpose();
  const Eigen::MatrixXd cov = (C.transpose() * C) / static_cast<double>(n - 1);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  // eigenvalues ascending: take the last k, reversed
  p.components.resize(d, k);
  p.explained_variance.resize(k);
  for (int i = 0; i < k; ++i) {
    p.components.col(i) = es.eigenvectors().col(d - 1 - i);
    p.explained_variance(i) = std::max(0.0, es.eigenvalues()(d - 1 - i));
    // sign convention: largest-magnitude entry positive, so results are reproducible
    Eigen::Index arg;
    p.components.col(i).cwiseAbs().maxCoeff(&arg);
    if (p.components(arg, i) < 0) p.components.col(i) *= -1.0;
  }
  const double total = es.eigenvalues().cwiseMax(0.0).sum();
  p.kept_fraction = total > 0 ? p.explained_variance.sum() / total : 1.0;
  return p;
}

}  // namespace harc::skeleton
