#include "harc/skeleton/knn.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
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
  norm2_ = x_.colwise().squaredNorm().transpose();
}

void KnnForecaster::set_k(int k) {
  if (k < 1) throw SkeletonError("kNN: k must be >= 1, got " + std::to_string(k));
  k_ = k;
}

double KnnForecaster::neighbour_distance(const Pose* history) const {
  const Eigen::VectorXd q = (codec_->input_features(history) - mean_).array() * inv_std_.array();
  Eigen::VectorXd d2 = norm2_ - 2.0 * (x_.transpose() * q);
  d2.array() += q.squaredNorm();
  const int k = std::min<int>(k_, static_cast<int>(d2.size()));
  std::vector<double> v(d2.data(), d2.data() + d2.size());
  std::nth_element(v.begin(), v.begin() + (k - 1), v.end());
  std::sort(v.begin(), v.begin() + k);
  double sum = 0;
  for (int i = 0; i < k; ++i) sum += std::sqrt(std::max(0.0, v[static_cast<std::size_t>(i)]));
  return sum / k / std::sqrt(static_cast<double>(q.size()));
}

Forecast KnnForecaster::predict(const Pose* history) const {
  const Eigen::VectorXd q = (codec_->input_features(history) - mean_).array() * inv_std_.array();
  // ‖x_i − q‖² = ‖x_i‖² − 2 x_i·q + ‖q‖²; the last term is the same for every i
  const Eigen::VectorXd d2 = norm2_ - 2.0 * (x_.transpose() * q);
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

namespace {
constexpr char kMagic[8] = {'H', 'A', 'R', 'C', 'K', 'N', 'N', 'F'};
constexpr std::uint32_t kVersion = 1;
template <typename T>
void put(std::ostream& o, T v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
T get(std::istream& in, const std::string& src) {
  T v;
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (in.gcount() != static_cast<std::streamsize>(sizeof v))
    throw SkeletonError(src + ": truncated kNN model file");
  return v;
}
}  // namespace

void KnnForecaster::write(std::ostream& out) const {
  codec_->write(out);
  out.write(kMagic, sizeof kMagic);
  put<std::uint32_t>(out, kVersion);
  put<std::int32_t>(out, k_);
  put<std::int32_t>(out, static_cast<std::int32_t>(x_.cols()));
  put<std::int32_t>(out, static_cast<std::int32_t>(x_.rows()));
  put<std::int32_t>(out, static_cast<std::int32_t>(y_.rows()));
  for (Eigen::Index i = 0; i < mean_.size(); ++i) put<double>(out, mean_(i));
  for (Eigen::Index i = 0; i < inv_std_.size(); ++i) put<double>(out, inv_std_(i));
  for (const Eigen::MatrixXd* m : {&x_, &y_})
    for (Eigen::Index i = 0; i < m->size(); ++i) put<float>(out, static_cast<float>(m->data()[i]));
  if (!out) throw SkeletonError("kNN model: write failed");
}

void KnnForecaster::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SkeletonError("cannot write kNN model '" + path + "'");
  write(out);
}

std::unique_ptr<KnnForecaster> KnnForecaster::read(std::istream& in, const std::string& src) {
  std::unique_ptr<KnnForecaster> m(new KnnForecaster());
  m->codec_ = GmmForecaster::read(in, src);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (in.gcount() != sizeof magic || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw SkeletonError(src + ": no kNN block after the GMM codec (bad magic)");
  const auto version = get<std::uint32_t>(in, src);
  if (version != kVersion)
    throw SkeletonError(src + ": kNN model version " + std::to_string(version) +
                        ", this build reads version " + std::to_string(kVersion));
  m->k_ = get<std::int32_t>(in, src);
  const auto n = get<std::int32_t>(in, src), din = get<std::int32_t>(in, src),
             dout = get<std::int32_t>(in, src);
  const int expect_out = m->codec_->config().pose_components * m->codec_->config().output_dct;
  if (m->k_ < 1 || n < 1 || n > 10'000'000 || din != m->codec_->input_dim() || dout != expect_out)
    throw SkeletonError(
        src + ": kNN sizes k " + std::to_string(m->k_) + ", N " + std::to_string(n) + ", d_I " +
        std::to_string(din) + ", d_O " + std::to_string(dout) + " do not fit the codec (d_I " +
        std::to_string(m->codec_->input_dim()) + ", d_O " + std::to_string(expect_out) + ")");
  m->mean_.resize(din);
  m->inv_std_.resize(din);
  for (int i = 0; i < din; ++i) m->mean_(i) = get<double>(in, src);
  for (int i = 0; i < din; ++i) m->inv_std_(i) = get<double>(in, src);
  m->x_.resize(din, n);
  m->y_.resize(dout, n);
  for (Eigen::MatrixXd* mat : {&m->x_, &m->y_})
    for (Eigen::Index i = 0; i < mat->size(); ++i) mat->data()[i] = get<float>(in, src);
  if (!m->mean_.allFinite() || !m->inv_std_.allFinite() || !m->x_.allFinite() || !m->y_.allFinite())
    throw SkeletonError(src + ": non-finite values in the kNN model");
  m->norm2_ = m->x_.colwise().squaredNorm().transpose();
  return m;
}

std::unique_ptr<KnnForecaster> KnnForecaster::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SkeletonError("cannot open kNN model '" + path + "'");
  return read(in, path);
}

}  // namespace harc::skeleton
