#include "harc/skeleton/gmr.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {

Gmr::Gmr(const Gmm& g, int input_dim) : din_(input_dim), dout_(g.dim() - input_dim) {
  if (g.size() == 0) throw SkeletonError("GMR: empty mixture");
  if (input_dim < 1 || input_dim >= g.dim())
    throw SkeletonError("GMR: input dimension " + std::to_string(input_dim) + " outside [1, " +
                        std::to_string(g.dim()) + ")");
  const double log2pi = 1.8378770664093453;
  for (int k = 0; k < g.size(); ++k) {
    const auto& mu = g.means[static_cast<std::size_t>(k)];
    const auto& S = g.covs[static_cast<std::size_t>(k)];
    const Eigen::MatrixXd Sii = S.topLeftCorner(din_, din_);
    Eigen::LLT<Eigen::MatrixXd> llt(Sii);
    if (llt.info() != Eigen::Success)
      throw SkeletonError("GMR: Σ^II of component " + std::to_string(k) +
                          " is not positive definite");
    const Eigen::MatrixXd L = llt.matrixL();
    inv_l_.push_back(L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(din_, din_)));
    const Eigen::MatrixXd Soi = S.bottomLeftCorner(dout_, din_);
    const Eigen::MatrixXd A = llt.solve(Soi.transpose()).transpose();  // Σ^OI (Σ^II)⁻¹
    reg_.push_back(A);
    cond_cov_.push_back(S.bottomRightCorner(dout_, dout_) - A * Soi.transpose());
    mu_in_.push_back(mu.head(din_));
    mu_out_.push_back(mu.tail(dout_));
    log_w_.push_back(std::log(g.weights[static_cast<std::size_t>(k)]) -
                     L.diagonal().array().log().sum() - 0.5 * din_ * log2pi);
  }
}

Eigen::VectorXd Gmr::responsibilities(const Eigen::VectorXd& x, double* log_marginal) const {
  const int K = size();
  Eigen::VectorXd lp(K);
  for (int k = 0; k < K; ++k)
    lp(k) = log_w_[static_cast<std::size_t>(k)] -
            0.5 * (inv_l_[static_cast<std::size_t>(k)] * (x - mu_in_[static_cast<std::size_t>(k)]))
                      .squaredNorm();
  const double mx = lp.maxCoeff();
  Eigen::VectorXd h = (lp.array() - mx).exp();
  const double total = h.sum();
  if (log_marginal) *log_marginal = mx + std::log(total);
  return h / total;
}

Eigen::VectorXd Gmr::conditional_mean(int k, const Eigen::VectorXd& x) const {
  const auto i = static_cast<std::size_t>(k);
  return mu_out_[i] + reg_[i] * (x - mu_in_[i]);
}

Eigen::VectorXd Gmr::predict(const Eigen::VectorXd& x, Eigen::VectorXd* h_out,
                             double* log_marginal) const {
  const Eigen::VectorXd h = responsibilities(x, log_marginal);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(dout_);
  for (int k = 0; k < size(); ++k)
    if (h(k) > 1e-12)
      y += h(k) * conditional_mean(k, x);  // the rest contributes < 1e-12 of the mass
  if (h_out) *h_out = h;
  return y;
}

}  // namespace harc::skeleton
