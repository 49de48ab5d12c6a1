#include "harc/skeleton/gmm.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <string>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {
namespace {
constexpr double kLog2Pi = 1.8378770664093453;

Eigen::LLT<Eigen::MatrixXd> checked_llt(const Eigen::MatrixXd& cov) {
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success)
    throw SkeletonError("GMM covariance is not positive definite (raise reg)");
  return llt;
}
}  // namespace

Eigen::VectorXd log_gaussian(const Eigen::MatrixXd& X, const Eigen::VectorXd& mu,
                             const Eigen::MatrixXd& cov) {
  const auto llt = checked_llt(cov);
  const Eigen::MatrixXd L = llt.matrixL();
  const Eigen::MatrixXd D = (X.rowwise() - mu.transpose()).transpose();  // d × n
  const Eigen::MatrixXd Y = L.triangularView<Eigen::Lower>().solve(D);
  const double log_det = 2.0 * L.diagonal().array().log().sum();
  return (-0.5 *
          (Y.colwise().squaredNorm().array() + static_cast<double>(mu.size()) * kLog2Pi + log_det))
      .matrix()
      .transpose();
}

std::vector<int> kmeans(const Eigen::MatrixXd& X, int k, int iterations, std::mt19937_64& rng) {
  const auto n = X.rows();
  if (k < 1 || n < k)
    throw SkeletonError("K-means: " + std::to_string(n) + " samples for " + std::to_string(k) +
                        " clusters");
  Eigen::MatrixXd C(k, X.cols());
  // k-means++ seeding
  std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
  C.row(0) = X.row(pick(rng));
  Eigen::VectorXd d2 = (X.rowwise() - C.row(0)).rowwise().squaredNorm();
  for (int c = 1; c < k; ++c) {
    const double total = d2.sum();
    Eigen::Index chosen = pick(rng);
    if (total > 0) {
      double r = std::uniform_real_distribution<double>(0.0, total)(rng);
      for (Eigen::Index i = 0; i < n; ++i) {
        r -= d2(i);
        if (r <= 0) {
          chosen = i;
          break;
        }
      }
    }
    C.row(c) = X.row(chosen);
    d2 = d2.cwiseMin((X.rowwise() - C.row(c)).rowwise().squaredNorm());
  }
  std::vector<int> labels(static_cast<std::size_t>(n), 0);
  const Eigen::VectorXd xn = X.rowwise().squaredNorm();
  for (int it = 0; it < iterations; ++it) {
    const Eigen::MatrixXd dist = (-2.0 * X * C.transpose()).colwise() + xn;  // n × k (+|c|² below)
    const Eigen::RowVectorXd cn = C.rowwise().squaredNorm().transpose();
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best;
      (dist.row(i) + cn).minCoeff(&best);
      if (labels[static_cast<std::size_t>(i)] != static_cast<int>(best)) changed = true;
      labels[static_cast<std::size_t>(i)] = static_cast<int>(best);
    }
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, X.cols());
    Eigen::VectorXd cnt = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i)
      sum.row(labels[static_cast<std::size_t>(i)]) += X.row(i),
          cnt(labels[static_cast<std::size_t>(i)]) += 1;
    for (int c = 0; c < k; ++c) {
      if (cnt(c) > 0) C.row(c) = sum.row(c) / cnt(c);
      else C.row(c) = X.row(pick(rng));  // empty cluster: re-seed
    }
    if (!changed && it > 0) break;
  }
  return labels;
}

EmResult fit_gmm(const Eigen::MatrixXd& X, const EmConfig& cfg, const std::vector<int>* labels) {
  const auto n = X.rows();
  const auto d = X.cols();
  const int K = cfg.components;
  if (n == 0 || d == 0) throw SkeletonError("GMM: empty training set");
  if (!X.allFinite()) throw SkeletonError("GMM: training set contains non-finite values");
  if (K < 1 || n < K)
    throw SkeletonError("GMM: " + std::to_string(n) + " samples for " + std::to_string(K) +
                        " components");
  std::mt19937_64 rng(cfg.seed);
  const Eigen::RowVectorXd gmean = X.colwise().mean();
  const double mean_var = (X.rowwise() - gmean).squaredNorm() / static_cast<double>(n * d);
  const double reg = cfg.reg * std::max(mean_var, 1e-12);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(d, d);

  // initial responsibilities (hard)
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, K);
  std::vector<int> init;
  if (cfg.init == GmmInit::kLabels) {
    if (!labels || static_cast<Eigen::Index>(labels->size()) != n)
      throw SkeletonError("GMM: label initialisation needs one label per sample");
    init = *labels;
  } else if (cfg.init == GmmInit::kKMeans) {
    init = kmeans(X, K, cfg.kmeans_iterations, rng);
  } else {
    std::uniform_int_distribution<int> u(0, K - 1);
    init.resize(static_cast<std::size_t>(n));
    for (auto& l : init) l = u(rng);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const int l = init[static_cast<std::size_t>(i)];
    if (l < 0 || l >= K)
      throw SkeletonError("GMM: initial label " + std::to_string(l) + " outside [0, K)");
    R(i, l) = 1.0;
  }

  EmResult res;
  Gmm& g = res.gmm;
  g.weights.assign(static_cast<std::size_t>(K), 1.0 / K);
  g.means.assign(static_cast<std::size_t>(K), Eigen::VectorXd::Zero(d));
  g.covs.assign(static_cast<std::size_t>(K), I);
  const Eigen::MatrixXd global_cov =
      (X.rowwise() - gmean).transpose() * (X.rowwise() - gmean) / static_cast<double>(n) + reg * I;
  Eigen::VectorXd worst_ll = Eigen::VectorXd::Zero(n);
  double prev = -std::numeric_limits<double>::infinity();
  for (int it = 0; it < cfg.max_iterations; ++it) {
    // M-step
    for (int k = 0; k < K; ++k) {
      const double nk = R.col(k).sum();
      if (nk < 1e-8 * static_cast<double>(n) ||
          nk < 1.0) {  // dead component: re-seed on the worst-explained sample
        Eigen::Index w = 0;
        worst_ll.minCoeff(&w);
        worst_ll(w) = std::numeric_limits<double>::infinity();
        g.means[static_cast<std::size_t>(k)] = X.row(w).transpose();
        g.covs[static_cast<std::size_t>(k)] = global_cov * 0.1 + reg * I;
        g.weights[static_cast<std::size_t>(k)] = 1.0 / static_cast<double>(n);
        continue;
      }
      const Eigen::VectorXd mu = (X.transpose() * R.col(k)) / nk;
      const Eigen::MatrixXd D = X.rowwise() - mu.transpose();
      Eigen::MatrixXd cov =
          (D.transpose() * (D.array().colwise() * R.col(k).array()).matrix()) / nk;
      cov.diagonal().array() += reg;
      g.means[static_cast<std::size_t>(k)] = mu;
      g.covs[static_cast<std::size_t>(k)] = cov;
      g.weights[static_cast<std::size_t>(k)] = nk / static_cast<double>(n);
    }
    double wsum = 0;
    for (double w : g.weights) wsum += w;
    for (double& w : g.weights) w /= wsum;
    // E-step
    Eigen::MatrixXd logp(n, K);
    for (int k = 0; k < K; ++k)
      logp.col(k) =
          log_gaussian(X, g.means[static_cast<std::size_t>(k)], g.covs[static_cast<std::size_t>(k)])
              .array() +
          std::log(g.weights[static_cast<std::size_t>(k)]);
    const Eigen::VectorXd mx = logp.rowwise().maxCoeff();
    const Eigen::VectorXd lse =
        mx.array() + (logp.colwise() - mx).array().exp().rowwise().sum().log();
    R = (logp.colwise() - lse).array().exp();
    worst_ll = lse;
    const double ll = lse.mean();
    res.iterations = it + 1;
    res.mean_log_likelihood = ll;
    if (ll - prev < cfg.tolerance && it > 0) {
      res.converged = true;
      break;
    }
    prev = ll;
  }
  return res;
}

}  // namespace harc::skeleton
