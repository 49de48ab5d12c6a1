#pragma once
// Gaussian Mixture Regression (thesis §5.3.1; digest in reference/algorithms.md §3):
//   h_k(x_I) = π_k N(x_I | μ_k^I, Σ_k^II) / Σ_j π_j N(x_I | μ_j^I, Σ_j^II)
//   m_k(x_I) = μ_k^O + Σ_k^OI (Σ_k^II)⁻¹ (x_I − μ_k^I)
//   S_k      = Σ_k^OO − Σ_k^OI (Σ_k^II)⁻¹ Σ_k^IO
//   E[x_O | x_I] = Σ_k h_k m_k
//   log p(x_I)   = log Σ_k π_k N(x_I | μ_k^I, Σ_k^II)   (the input marginal: familiarity)
// Per component the constructor precomputes (Σ_k^II)⁻¹ as an inverse Cholesky factor and the
// regression matrix, so a query costs K·(d_I² + d_O·d_I) multiply-adds.
#include <Eigen/Core>
#include <vector>

#include "harc/skeleton/gmm.hpp"

namespace harc::skeleton {

class Gmr {
 public:
  /// @param joint GMM over [x_I; x_O]
  /// @param input_dim d_I, 1 ≤ d_I < joint.dim()
  /// @throws SkeletonError for a bad split or a non positive-definite Σ^II.
  Gmr(const Gmm& joint, int input_dim);

  int input_dim() const { return din_; }
  int output_dim() const { return dout_; }
  int size() const { return static_cast<int>(log_w_.size()); }

  /// h_k(x_I), sums to 1; writes log p(x_I) into *log_marginal when given.
  Eigen::VectorXd responsibilities(const Eigen::VectorXd& x_in,
                                   double* log_marginal = nullptr) const;
  /// m_k(x_I).
  Eigen::VectorXd conditional_mean(int k, const Eigen::VectorXd& x_in) const;
  /// S_k.
  const Eigen::MatrixXd& conditional_cov(int k) const {
    return cond_cov_[static_cast<std::size_t>(k)];
  }
  /// Σ_k h_k m_k; writes h into *h and log p(x_I) into *log_marginal when given.
  Eigen::VectorXd predict(const Eigen::VectorXd& x_in, Eigen::VectorXd* h = nullptr,
                          double* log_marginal = nullptr) const;

 private:
  int din_, dout_;
  std::vector<double> log_w_;  // log π_k − ½ log|Σ_k^II| − ½ d_I log 2π
  std::vector<Eigen::VectorXd> mu_in_, mu_out_;
  std::vector<Eigen::MatrixXd> inv_l_;  // L⁻¹ with Σ^II = L Lᵀ
  std::vector<Eigen::MatrixXd> reg_;    // Σ^OI (Σ^II)⁻¹
  std::vector<Eigen::MatrixXd> cond_cov_;
};

}  // namespace harc::skeleton
