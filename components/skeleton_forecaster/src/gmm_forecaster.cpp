#include "harc/skeleton/gmm_forecaster.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <random>

#include "harc/skeleton/dtw.hpp"
#include "harc/skeleton/error.hpp"

namespace harc::skeleton {
namespace {

constexpr char kMagic[8] = {'H', 'A', 'R', 'C', 'G', 'M', 'M', 'F'};
constexpr std::uint32_t kVersion = 3;  // 3: + canonical_yaw; 2: + familiarity guard; 1, 2 read
constexpr const char* kLayout = "kinect_v2_25";
using Vec75 = Eigen::Matrix<double, 3 * kJoints, 1>;

Vec75 flat(const Pose& p) { return Eigen::Map<const Vec75>(p.data()); }

// Rotation about z that turns the body's left→right axis (shoulders + hips, in the ground plane)
// of `p` onto +x: the body-centred frame (identity when `on` is false).
Eigen::Matrix3d facing(const Pose& p, bool on) {
  if (!on) return Eigen::Matrix3d::Identity();
  const Eigen::RowVector3d across =
      p.row(kShoulderR) - p.row(kShoulderL) + p.row(kHipR) - p.row(kHipL);
  const double yaw =
      std::hypot(across.x(), across.y()) > 1e-6 ? std::atan2(across.y(), across.x()) : 0.0;
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, s, 0, -s, c, 0, 0, 0, 1;  // R_z(−yaw)
  return R;
}

Eigen::MatrixXd pca_trajectory(const Pca& pca, const Pose* frames, int n, const Pose& ref,
                               bool canonical) {
  Eigen::MatrixXd Z(n, pca.components.cols());
  const Eigen::RowVector3d root = ref.row(kSpineBase);
  const Eigen::Matrix3d Rt = facing(ref, canonical).transpose();
  for (int t = 0; t < n; ++t) {
    const Pose rel = (frames[t].rowwise() - root) * Rt;
    Z.row(t) = pca.project(flat(rel)).transpose();
  }
  return Z;
}

Eigen::VectorXd input_features_of(const Pca& pca, const Eigen::MatrixXd& in_basis, const Pose* h,
                                  bool canonical) {
  const auto P = pca.components.cols();
  const Eigen::MatrixXd Z = pca_trajectory(pca, h, kObserved, h[kObserved - 1], canonical);
  const Eigen::RowVectorXd now = Z.row(kObserved - 1);
  const Eigen::MatrixXd past = Z.topRows(kObserved - 1).rowwise() - now;
  const Eigen::MatrixXd C = in_basis.transpose() * past;  // c_in × P
  Eigen::VectorXd x(P + C.size());
  x.head(P) = now.transpose();
  x.tail(C.size()) = Eigen::Map<const Eigen::VectorXd>(C.data(), C.size());
  return x;
}

// x_O: DCT coefficients (c_out × P, column-major) of the future displacements in PCA space.
Eigen::VectorXd output_features_of(const Pca& pca, const Eigen::MatrixXd& out_basis,
                                   const Pose& current, const Pose* future, bool canonical) {
  Eigen::MatrixXd Y(kHorizon, pca.components.cols());
  const Eigen::Matrix3d Rt = facing(current, canonical).transpose();
  for (int t = 0; t < kHorizon; ++t)
    Y.row(t) = (pca.components.transpose() * flat(Pose((future[t] - current) * Rt))).transpose();
  const Eigen::MatrixXd C = out_basis.transpose() * Y;
  return Eigen::Map<const Eigen::VectorXd>(C.data(), C.size());
}

void check_config(const GmmForecasterConfig& c) {
  auto bad = [](const std::string& f, const std::string& why) {
    throw SkeletonError("GMM forecaster config: " + f + " " + why);
  };
  if (c.pose_components < 1 || c.pose_components > 3 * kJoints)
    bad("pose_components", "must be in [1, 75]");
  if (c.clusters < 1) bad("clusters", "must be >= 1");
  if (c.input_dct < 1 || c.input_dct > kObserved - 1) bad("input_dct", "must be in [1, 11]");
  if (c.output_dct < 1 || c.output_dct > kHorizon) bad("output_dct", "must be in [1, 60]");
  if (!(c.reg > 0) || !std::isfinite(c.reg)) bad("reg", "must be > 0");
  if (c.dtw_subsample < 1) bad("dtw_subsample", "must be >= 1");
  if (c.max_windows < c.clusters) bad("max_windows", "must be >= clusters");
  if (c.hypotheses < 1 || c.hypotheses > c.clusters) bad("hypotheses", "must be in [1, clusters]");
  if (c.em_iterations < 1) bad("em_iterations", "must be >= 1");
}

// --- binary helpers -------------------------------------------------------------------------
struct Writer {
  std::ostream& o;
  void u32(std::uint32_t v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
  void i32(std::int32_t v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
  void f64(double v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    o.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  void mat(const Eigen::MatrixXd& m) {
    u32(static_cast<std::uint32_t>(m.rows()));
    u32(static_cast<std::uint32_t>(m.cols()));
    o.write(reinterpret_cast<const char*>(m.data()),
            static_cast<std::streamsize>(sizeof(double) * static_cast<std::size_t>(m.size())));
  }
  // symmetric matrix: size, then the lower triangle column by column as float32 (keeps the
  // committed default model small; covariances are regularised, so float precision is ample)
  void sym_f32(const Eigen::MatrixXd& m) {
    u32(static_cast<std::uint32_t>(m.rows()));
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = c; r < m.rows(); ++r) {
        const float v = static_cast<float>(m(r, c));
        o.write(reinterpret_cast<const char*>(&v), sizeof v);
      }
  }
};
struct Reader {
  std::istream& in;
  const std::string& src;
  [[noreturn]] void fail(const std::string& what) const { throw SkeletonError(src + ": " + what); }
  void raw(void* p, std::size_t n) {
    in.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in.gcount()) != n) fail("truncated GMM model file");
  }
  std::uint32_t u32() {
    std::uint32_t v;
    raw(&v, sizeof v);
    return v;
  }
  std::int32_t i32() {
    std::int32_t v;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v;
    raw(&v, sizeof v);
    if (!std::isfinite(v)) fail("non-finite value in model");
    return v;
  }
  std::string str() {
    const auto n = u32();
    if (n > 4096) fail("implausible string length in model");
    std::string s(n, '\0');
    raw(s.data(), n);
    return s;
  }
  Eigen::MatrixXd mat(Eigen::Index rows, Eigen::Index cols, const char* what) {
    const auto r = u32(), c = u32();
    if (r != rows || c != cols)
      fail(std::string(what) + " is " + std::to_string(r) + "x" + std::to_string(c) +
           ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
    Eigen::MatrixXd m(rows, cols);
    raw(m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
    if (!m.allFinite()) fail(std::string(what) + " has non-finite entries");
    return m;
  }
  Eigen::MatrixXd sym_f32(Eigen::Index n, const char* what) {
    const auto r = u32();
    if (r != n)
      fail(std::string(what) + " has size " + std::to_string(r) + ", expected " +
           std::to_string(n));
    Eigen::MatrixXd m(n, n);
    for (Eigen::Index c = 0; c < n; ++c)
      for (Eigen::Index k = c; k < n; ++k) {
        float v;
        raw(&v, sizeof v);
        m(k, c) = m(c, k) = v;
      }
    if (!m.allFinite()) fail(std::string(what) + " has non-finite entries");
    return m;
  }
};

}  // namespace

const char* to_string(ClusterInit i) {
  switch (i) {
    case ClusterInit::kRandom: return "random";
    case ClusterInit::kKMeans: return "kmeans";
    case ClusterInit::kDtwKMeans: return "dtw_kmeans";
  }
  return "?";
}

ClusterInit parse_cluster_init(const std::string& s) {
  if (s == "random") return ClusterInit::kRandom;
  if (s == "kmeans") return ClusterInit::kKMeans;
  if (s == "dtw_kmeans") return ClusterInit::kDtwKMeans;
  throw SkeletonError("unknown cluster initialisation '" + s + "' (random | kmeans | dtw_kmeans)");
}

GmmForecaster::GmmForecaster(GmmForecasterConfig cfg, Pca pca, Gmm gmm)
    : cfg_(std::move(cfg)),
      pca_(std::move(pca)),
      gmm_(std::move(gmm)),
      in_basis_(dct_basis(kObserved - 1, cfg_.input_dct)),
      out_basis_(dct_basis(kHorizon, cfg_.output_dct)),
      gmr_(std::make_unique<Gmr>(gmm_, input_dim())) {}

Eigen::VectorXd GmmForecaster::input_features(const Pose* h) const {
  return input_features_of(pca_, in_basis_, h, cfg_.canonical_yaw);
}

std::vector<Pose> GmmForecaster::decode(const Pose& current, const Eigen::VectorXd& x_out) const {
  const Eigen::Map<const Eigen::MatrixXd> C(x_out.data(), cfg_.output_dct, cfg_.pose_components);
  const Eigen::MatrixXd Y = out_basis_ * C;                       // 60 × P displacement
  const Eigen::MatrixXd D = pca_.components * Y.transpose();      // 75 × 60
  const Eigen::Matrix3d R = facing(current, cfg_.canonical_yaw);  // body frame → input frame
  std::vector<Pose> out(kHorizon);
  for (int t = 0; t < kHorizon; ++t)
    out[static_cast<std::size_t>(t)] = current + Eigen::Map<const Pose>(D.col(t).data()) * R;
  return out;
}

Eigen::VectorXd GmmForecaster::output_features(const Pose& current, const Pose* future) const {
  return output_features_of(pca_, out_basis_, current, future, cfg_.canonical_yaw);
}

double GmmForecaster::familiarity(const Pose* history) const {
  double log_p = 0;
  gmr_->responsibilities(input_features(history), &log_p);
  return log_p / input_dim();
}

Forecast GmmForecaster::predict(const Pose* history) const { return predict(history, nullptr); }

Forecast GmmForecaster::predict(const Pose* history, double* familiarity) const {
  const Eigen::VectorXd x = input_features(history);
  Eigen::VectorXd h;
  double log_p = 0;
  const Eigen::VectorXd mean = gmr_->predict(x, &h, &log_p);
  if (familiarity) *familiarity = log_p / input_dim();
  const Pose& current = history[kObserved - 1];
  Forecast f;
  f.mean = decode(current, mean);
  std::vector<int> idx(static_cast<std::size_t>(h.size()));
  std::iota(idx.begin(), idx.end(), 0);
  const int K = std::min(cfg_.hypotheses, static_cast<int>(idx.size()));
  std::partial_sort(idx.begin(), idx.begin() + K, idx.end(),
                    [&](int a, int b) { return h(a) > h(b); });
  double total = 0;
  for (int k = 0; k < K; ++k) total += h(idx[static_cast<std::size_t>(k)]);
  for (int k = 0; k < K; ++k) {
    const int c = idx[static_cast<std::size_t>(k)];
    f.hypotheses.push_back(decode(current, gmr_->conditional_mean(c, x)));
    f.probabilities.push_back(total > 0 ? h(c) / total : 1.0 / K);
  }
  return f;
}

std::unique_ptr<GmmForecaster> GmmForecaster::train(const Dataset& data,
                                                    const GmmForecasterConfig& cfg,
                                                    GmmTrainReport* report) {
  check_config(cfg);
  GmmTrainReport rep;
  rep.windows_available = static_cast<int>(data.windows.size());
  if (data.windows.empty())
    throw SkeletonError("GMM forecaster: empty training set (no complete 12+60-frame windows)");
  std::mt19937_64 rng(cfg.seed);

  // 1. gesture-balanced sample of windows
  std::vector<double> weight(data.windows.size(), 1.0);
  if (cfg.balance_segments) {
    std::vector<std::vector<int>> seg_of(data.sequences.size());
    for (std::size_t s = 0; s < data.sequences.size(); ++s) {
      const auto segs =
          segment_by_hand_speed(data.filled[s], data.sequences[s].fps, cfg.segmentation);
      rep.segments += static_cast<int>(segs.size());
      seg_of[s].assign(data.filled[s].size(), 0);
      for (std::size_t k = 0; k < segs.size(); ++k)
        for (int f = segs[k].begin; f < segs[k].end; ++f)
          seg_of[s][static_cast<std::size_t>(f)] = static_cast<int>(k);
    }
    std::vector<std::vector<int>> count(data.sequences.size());
    for (std::size_t s = 0; s < data.sequences.size(); ++s)
      count[s].assign(data.filled[s].size() + 1, 0);
    auto seg = [&](const WindowRef& w) {
      return seg_of[static_cast<std::size_t>(w.seq)]
                   [static_cast<std::size_t>(w.start + kObserved - 1)];
    };
    for (const auto& w : data.windows)
      ++count[static_cast<std::size_t>(w.seq)][static_cast<std::size_t>(seg(w))];
    for (std::size_t i = 0; i < data.windows.size(); ++i)
      weight[i] = 1.0 / count[static_cast<std::size_t>(data.windows[i].seq)]
                             [static_cast<std::size_t>(seg(data.windows[i]))];
  }
  std::vector<std::pair<double, int>>
      keys;  // Efraimidis-Spirakis weighted sampling without replacement
  std::uniform_real_distribution<double> u01(1e-12, 1.0);
  for (std::size_t i = 0; i < data.windows.size(); ++i)
    keys.emplace_back(std::log(u01(rng)) / weight[i], static_cast<int>(i));
  const std::size_t n =
      std::min<std::size_t>(keys.size(), static_cast<std::size_t>(cfg.max_windows));
  std::partial_sort(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(n), keys.end(),
                    [](auto& a, auto& b) { return a.first > b.first; });
  std::vector<WindowRef> use;
  for (std::size_t i = 0; i < n; ++i)
    use.push_back(data.windows[static_cast<std::size_t>(keys[i].second)]);
  rep.windows_used = static_cast<int>(use.size());
  if (static_cast<int>(use.size()) < 2 * cfg.clusters)
    throw SkeletonError("GMM forecaster: " + std::to_string(use.size()) + " training windows for " +
                        std::to_string(cfg.clusters) + " clusters (need at least 2 per cluster)");

  // 2. per-frame PCA of root-relative poses
  auto frames_of = [&](const WindowRef& w) {
    return &data.filled[static_cast<std::size_t>(w.seq)][static_cast<std::size_t>(w.start)];
  };
  Pca pca;
  {
    std::vector<Vec75> rows;
    for (const auto& w : use) {
      const Pose* f = frames_of(w);
      const Eigen::RowVector3d root = f[kObserved - 1].row(kSpineBase);
      const Eigen::Matrix3d Rt = facing(f[kObserved - 1], cfg.canonical_yaw).transpose();
      for (int t = 0; t < kObserved + kHorizon; t += 6)
        rows.push_back(flat(Pose((f[t].rowwise() - root) * Rt)));
    }
    Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), 3 * kJoints);
    for (std::size_t i = 0; i < rows.size(); ++i)
      X.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    pca = fit_pca(X, cfg.pose_components);
    rep.pca_kept_variance = pca.kept_fraction;
  }

  // 3. features
  const Eigen::MatrixXd in_basis = dct_basis(kObserved - 1, cfg.input_dct),
                        out_basis = dct_basis(kHorizon, cfg.output_dct);
  const int din = cfg.pose_components * (1 + cfg.input_dct),
            dout = cfg.pose_components * cfg.output_dct;
  Eigen::MatrixXd X(static_cast<Eigen::Index>(use.size()), din + dout);
  for (std::size_t i = 0; i < use.size(); ++i) {
    const Pose* f = frames_of(use[i]);
    X.row(static_cast<Eigen::Index>(i))
        << input_features_of(pca, in_basis, f, cfg.canonical_yaw).transpose(),
        output_features_of(pca, out_basis, f[kObserved - 1], f + kObserved, cfg.canonical_yaw)
            .transpose();
  }

  // 4. clustering initialisation, then EM
  const auto t0 = std::chrono::steady_clock::now();
  EmConfig em;
  em.components = cfg.clusters;
  em.max_iterations = cfg.em_iterations;
  em.reg = cfg.reg;
  em.seed = cfg.seed;
  std::vector<int> labels;
  if (cfg.init == ClusterInit::kDtwKMeans) {
    std::vector<Series> series;
    for (const auto& w : use) {
      const Pose* f = frames_of(w);
      const Eigen::MatrixXd Z =
          pca_trajectory(pca, f, kObserved + kHorizon, f[kObserved - 1], cfg.canonical_yaw);
      Series s((kObserved + kHorizon + cfg.dtw_subsample - 1) / cfg.dtw_subsample, Z.cols());
      for (Eigen::Index r = 0; r < s.rows(); ++r) s.row(r) = Z.row(r * cfg.dtw_subsample);
      series.push_back(std::move(s));
    }
    labels = dtw_kmeans(series, cfg.clusters, 10, cfg.dtw_band, rng).labels;
    em.init = GmmInit::kLabels;
  } else {
    em.init = cfg.init == ClusterInit::kKMeans ? GmmInit::kKMeans : GmmInit::kRandom;
  }
  const auto t1 = std::chrono::steady_clock::now();
  EmResult fit = fit_gmm(X, em, labels.empty() ? nullptr : &labels);
  const auto t2 = std::chrono::steady_clock::now();
  rep.seconds_init = std::chrono::duration<double>(t1 - t0).count();
  rep.seconds_em = std::chrono::duration<double>(t2 - t1).count();
  rep.em_iterations = fit.iterations;
  rep.mean_log_likelihood = fit.mean_log_likelihood;
  if (report) *report = rep;
  return std::unique_ptr<GmmForecaster>(new GmmForecaster(cfg, std::move(pca), std::move(fit.gmm)));
}

void GmmForecaster::write(std::ostream& out) const {
  Writer w{out};
  out.write(kMagic, sizeof kMagic);
  w.u32(kVersion);
  w.str(kLayout);
  w.i32(kObserved);
  w.i32(kHorizon);
  w.i32(cfg_.pose_components);
  w.i32(cfg_.clusters);
  w.i32(cfg_.input_dct);
  w.i32(cfg_.output_dct);
  w.i32(cfg_.hypotheses);
  w.f64(cfg_.reg);
  w.str(to_string(cfg_.init));
  w.i32(cfg_.canonical_yaw ? 1 : 0);
  w.mat(pca_.mean);
  w.mat(pca_.components);
  w.mat(pca_.explained_variance);
  w.i32(gmm_.size());
  for (int k = 0; k < gmm_.size(); ++k) {
    w.f64(gmm_.weights[static_cast<std::size_t>(k)]);
    w.mat(gmm_.means[static_cast<std::size_t>(k)]);
    w.sym_f32(gmm_.covs[static_cast<std::size_t>(k)]);
  }
  w.i32(guard_.enabled ? 1 : 0);
  w.f64(guard_.full_trust);
  w.f64(guard_.no_trust);
  w.i32(guard_.fallback_span);
  w.f64(guard_.fallback_tau);
  if (!out) throw SkeletonError("GMM model: write failed");
}

void GmmForecaster::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SkeletonError("cannot write GMM model '" + path + "'");
  write(out);
}

std::unique_ptr<GmmForecaster> GmmForecaster::read(std::istream& in, const std::string& src) {
  Reader r{in, src};
  char magic[8];
  r.raw(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof magic) != 0)
    r.fail("not a harc GMM forecaster model (bad magic)");
  const auto version = r.u32();
  if (version < 1 || version > kVersion)
    r.fail("GMM model version " + std::to_string(version) + ", this build reads version " +
           std::to_string(kVersion) + " (retrain it)");
  const std::string layout = r.str();
  if (layout != kLayout)
    r.fail("GMM model for skeleton layout '" + layout + "', this build uses '" + kLayout + "'");
  const int obs = r.i32(), hor = r.i32();
  if (obs != kObserved || hor != kHorizon)
    r.fail("GMM model windows " + std::to_string(obs) + "+" + std::to_string(hor) +
           " frames, this build uses " + std::to_string(kObserved) + "+" +
           std::to_string(kHorizon));
  GmmForecasterConfig cfg;
  cfg.pose_components = r.i32();
  cfg.clusters = r.i32();
  cfg.input_dct = r.i32();
  cfg.output_dct = r.i32();
  cfg.hypotheses = r.i32();
  cfg.reg = r.f64();
  cfg.init = parse_cluster_init(r.str());
  cfg.canonical_yaw = version >= 3 && r.i32() != 0;
  cfg.max_windows = std::max(cfg.max_windows, cfg.clusters);
  check_config(cfg);
  Pca pca;
  pca.mean = r.mat(3 * kJoints, 1, "PCA mean");
  pca.components = r.mat(3 * kJoints, cfg.pose_components, "PCA components");
  pca.explained_variance = r.mat(cfg.pose_components, 1, "PCA variances");
  const int K = r.i32();
  if (K != cfg.clusters)
    r.fail("mixture has " + std::to_string(K) + " components, header says " +
           std::to_string(cfg.clusters));
  const int d = cfg.pose_components * (1 + cfg.input_dct + cfg.output_dct);
  Gmm g;
  for (int k = 0; k < K; ++k) {
    g.weights.push_back(r.f64());
    g.means.push_back(r.mat(d, 1, "component mean"));
    g.covs.push_back(r.sym_f32(d, "component covariance"));
  }
  FamiliarityGuard guard;
  if (version >= 2) {
    guard.enabled = r.i32() != 0;
    guard.full_trust = r.f64();
    guard.no_trust = r.f64();
    guard.fallback_span = r.i32();
    guard.fallback_tau = r.f64();
    if (guard.enabled && !(guard.no_trust < guard.full_trust))
      r.fail("familiarity guard: no_trust must be below full_trust");
    if (guard.fallback_span < 2 || guard.fallback_span > kObserved || guard.fallback_tau < 0)
      r.fail("familiarity guard: fallback span must be in [2, 12] and tau >= 0");
  }
  auto m = std::unique_ptr<GmmForecaster>(new GmmForecaster(cfg, std::move(pca), std::move(g)));
  m->guard_ = guard;
  return m;
}

std::unique_ptr<GmmForecaster> GmmForecaster::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SkeletonError("cannot open GMM model '" + path + "'");
  return read(in, path);
}

}  // namespace harc::skeleton
