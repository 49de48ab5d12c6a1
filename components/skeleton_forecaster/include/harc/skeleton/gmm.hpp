#pragma once
// Gaussian mixture models fitted by expectation-maximisation with regularised full
// covariances, initialised by K-means (k-means++ seeding), by given labels (e.g. the DTW
// clustering) or randomly (thesis §5.3.1 compares the last two and keeps K-means).
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

namespace harc::skeleton {

struct Gmm {
  std::vector<double> weights;         ///< π_k, sum 1
  std::vector<Eigen::VectorXd> means;  ///< μ_k
  std::vector<Eigen::MatrixXd> covs;   ///< Σ_k (regularised, positive definite)
  int size() const { return static_cast<int>(weights.size()); }
  int dim() const { return means.empty() ? 0 : static_cast<int>(means.front().size()); }
};

enum class GmmInit { kRandom, kKMeans, kLabels };

struct EmConfig {
  int components = 100;
  int max_iterations = 100;
  double tolerance = 1e-5;  ///< stop when the mean log-likelihood gains less than this
  double reg = 1e-3;  ///< added to each covariance's diagonal, relative to the mean data variance
  GmmInit init = GmmInit::kKMeans;
  int kmeans_iterations = 30;
  std::uint64_t seed = 1;
};

struct EmResult {
  Gmm gmm;
  int iterations = 0;
  double mean_log_likelihood = 0.0;  ///< per sample, at the end
  bool converged = false;
};

/// Lloyd's K-means with k-means++ seeding. @return a label in [0, k) per row of X.
/// @throws SkeletonError when X has fewer rows than k.
std::vector<int> kmeans(const Eigen::MatrixXd& X, int k, int iterations, std::mt19937_64& rng);

/// EM for a GMM on the rows of X. With init = kLabels, `labels` (one per row, values in
/// [0, components)) give the initial hard assignment. A component that loses all its mass is
/// re-seeded on the worst-explained sample.
/// @throws SkeletonError for an empty or non-finite X, fewer rows than components, or
///         labels of the wrong size.
EmResult fit_gmm(const Eigen::MatrixXd& X, const EmConfig& cfg,
                 const std::vector<int>* labels = nullptr);

/// log N(x | μ, Σ) for every row of X (Σ must be positive definite).
Eigen::VectorXd log_gaussian(const Eigen::MatrixXd& X, const Eigen::VectorXd& mu,
                             const Eigen::MatrixXd& cov);

}  // namespace harc::skeleton
