#pragma once
// Principal component analysis (thesis §5.3.1: skeleton frames projected to N components).
#include <Eigen/Core>

namespace harc::skeleton {

struct Pca {
  Eigen::VectorXd mean;                ///< d
  Eigen::MatrixXd components;          ///< d × k, orthonormal columns, by decreasing variance
  Eigen::VectorXd explained_variance;  ///< k eigenvalues of the sample covariance

  Eigen::VectorXd project(const Eigen::VectorXd& x) const {
    return components.transpose() * (x - mean);
  }
  Eigen::VectorXd reconstruct(const Eigen::VectorXd& z) const { return mean + components * z; }
  /// Fraction of the total variance the k components keep (filled by fit_pca).
  double kept_fraction = 0.0;
};

/// @param samples n × d, one sample per row
/// @param k components to keep, 1 ≤ k ≤ d
/// @throws SkeletonError for n < 2, k out of range or non-finite samples.
Pca fit_pca(const Eigen::MatrixXd& samples, int k);

}  // namespace harc::skeleton
