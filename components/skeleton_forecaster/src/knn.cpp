#include "harc/skeleton/knn.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {

KnnForecaster::KnnForecaster(std::shared_ptr<const GmmForecaster> codec, const Dataset& train,
                             int k)
    : codec_(std::move(codec)), k_(k) {
  if (k < 1) throw SkeletonError("kNN: k must be >= 1, got " + std::to_string(k));
  if (train.windows.empty()) throw SkeletonError("kNN: empty training set");
  const auto n = static_cast<Eigen::Index>(train.windows.size());
  const int din = codec_->input_dim();
  Eigen::MatrixXd X(din, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const WindowRef& w = train.windows[static_cast<std::size_t>(i)];
    const Pose* h = train.history(w);
    X.col(i) = codec_->input_features(h);
    const Eigen::VectorXd y = codec_->output_features(h[kObserved - 1], h + kObserved);
    if (i == 0) y_.resize(y.size(), n);
    y_.col(i) = y;
  }
  mean_ = X.rowwise().mean();
  const Eigen::VectorXd var = (X.colwise() - mean_).array().square().rowwise().mean();
  inv_std_ = (var.array() + 1e-12).rsqrt();
  x_ = (X.colwise() - mean_).array().colwise() * inv_std_.array();
}

void KnnForecaster::set_k(int k) {
  if (k < 1) throw SkeletonError("kNN: k must be >= 1, got " + std::to_string(k));
  k_ = k;
}

Forecast KnnForecaster::predict(const Pose* history) const {
  const Eigen::VectorXd q = (codec_->input_features(history) - mean_).array() * inv_std_.array();
  const Eigen::VectorXd d2 = (x_.colwise() - q).colwise().squaredNorm().transpose();
  std::vector<int> idx(static_cast<std::size_t>(d2.size()));
  std::iota(idx.begin(), idx.end(), 0);
  const int k = std::min<int>(k_, static_cast<int>(idx.size()));
  std::nth_element(idx.begin(), idx.begin() + (k - 1), idx.end(),
                   [&](int a, int b) { return d2(a) < d2(b); });
  Eigen::VectorXd y = Eigen::VectorXd::Zero(y_.rows());
  for (int i = 0; i < k; ++i) y += y_.col(idx[static_cast<std::size_t>(i)]);
  y /= k;
  Forecast f;
  f.mean = codec_->decode(history[kObserved - 1], y);
  f.hypotheses = {f.mean};
  f.probabilities = {1.0};
  return f;
}

}  // namespace harc::skeleton
