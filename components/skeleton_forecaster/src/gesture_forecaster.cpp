#include "harc/skeleton/gesture_forecaster.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "harc/skeleton/dtw.hpp"
#include "harc/skeleton/error.hpp"

namespace harc::skeleton {
namespace {

void check_config(const GestureForecasterConfig& c) {
  auto bad = [](const std::string& field, const std::string& why) {
    throw SkeletonError("gesture forecaster: " + field + " " + why);
  };
  if (c.clusters < 1 || c.clusters > 64) bad("clusters", "must be in [1, 64]");
  if (c.components_per_cluster < 1 || c.components_per_cluster > 100)
    bad("components_per_cluster", "must be in [1, 100]");
  if (!(c.band_fraction > 0 && c.band_fraction <= 1)) bad("band_fraction", "must be in (0, 1]");
  if (c.dtw_subsample < 1 || c.dtw_subsample > 10) bad("dtw_subsample", "must be in [1, 10]");
  if (c.max_gesture_frames < 2 * c.dtw_subsample || c.max_gesture_frames > 900)
    bad("max_gesture_frames", "must be in [2 × dtw_subsample, 900]");
  if (c.max_gestures < c.clusters) bad("max_gestures", "must be ≥ clusters");
  if (c.kmedoid_iterations < 1 || c.kmedoid_iterations > 100)
    bad("kmedoid_iterations", "must be in [1, 100]");
  if (c.max_windows_per_cluster < 2) bad("max_windows_per_cluster", "must be ≥ 2");
  if (!(c.reg > 0) || !std::isfinite(c.reg)) bad("reg", "must be > 0");
  if (c.em_iterations < 1) bad("em_iterations", "must be ≥ 1");
  if (c.hypotheses < 1) bad("hypotheses", "must be ≥ 1");
}

struct Gesture {
  int seq = 0, begin = 0, end = 0;  // frames [begin, end) of sequence seq
};

}  // namespace

std::unique_ptr<GestureForecaster> GestureForecaster::train(
    std::shared_ptr<const GmmForecaster> codec, const Dataset& data,
    const GestureForecasterConfig& cfg, GestureTrainReport* report) {
  check_config(cfg);
  if (!codec) throw SkeletonError("gesture forecaster: no codec GMM");
  if (data.windows.empty()) throw SkeletonError("gesture forecaster: empty training set");
  GestureTrainReport rep;
  std::mt19937_64 rng(cfg.seed);
  const int pcs = codec->config().pose_components;
  const auto t0 = std::chrono::steady_clock::now();

  // 1. gestures; a gesture's frames before the first full history (frame 11) are dropped
  std::vector<Gesture> gestures;
  std::vector<std::vector<int>> gesture_of(data.sequences.size());  // per frame
  double frames_total = 0;
  for (std::size_t s = 0; s < data.sequences.size(); ++s) {
    gesture_of[s].assign(data.filled[s].size(), -1);
    if (static_cast<int>(data.filled[s].size()) < kObserved + cfg.dtw_subsample) continue;
    for (const Segment& seg :
         segment_by_hand_speed(data.filled[s], data.sequences[s].fps, cfg.segmentation)) {
      const int b = std::max(seg.begin, kObserved - 1);
      if (seg.end - b < 2 * cfg.dtw_subsample) {  // too short to be a series: join the previous
        if (!gestures.empty() && gestures.back().seq == static_cast<int>(s))
          for (int f = b; f < seg.end; ++f)
            gesture_of[s][static_cast<std::size_t>(f)] = static_cast<int>(gestures.size()) - 1;
        continue;
      }
      for (int f = b; f < seg.end; ++f)
        gesture_of[s][static_cast<std::size_t>(f)] = static_cast<int>(gestures.size());
      gestures.push_back({static_cast<int>(s), b, seg.end});
      frames_total += seg.end - b;
    }
  }
  rep.gestures = static_cast<int>(gestures.size());
  if (rep.gestures < cfg.clusters)
    throw SkeletonError("gesture forecaster: " + std::to_string(rep.gestures) + " gestures for " +
                        std::to_string(cfg.clusters) + " clusters");
  rep.mean_gesture_s = frames_total / rep.gestures / data.sequences.front().fps;

  // 2. series of per-frame PCA coordinates (each frame in its own body frame, as x_I's head)
  std::vector<Series> series;
  series.reserve(gestures.size());
  for (const Gesture& g : gestures) {
    const int end = std::min(g.end, g.begin + cfg.max_gesture_frames);
    Series z((end - g.begin + cfg.dtw_subsample - 1) / cfg.dtw_subsample, pcs);
    const auto& filled = data.filled[static_cast<std::size_t>(g.seq)];
    for (Eigen::Index r = 0; r < z.rows(); ++r) {
      const int f = g.begin + static_cast<int>(r) * cfg.dtw_subsample;
      z.row(r) =
          codec->input_features(&filled[static_cast<std::size_t>(f - (kObserved - 1))]).head(pcs);
    }
    series.push_back(std::move(z));
  }
  std::vector<int> order(series.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(cfg.max_gestures)));
  std::vector<Series> sample;
  for (int i : order) sample.push_back(series[static_cast<std::size_t>(i)]);
  rep.gestures_clustered = static_cast<int>(sample.size());
  const DtwKMedoidsResult km =
      dtw_kmedoids(sample, cfg.clusters, cfg.kmedoid_iterations, cfg.band_fraction, rng);
  std::vector<int> label(series.size(), 0);
  for (std::size_t i = 0; i < series.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int c = 0; c < cfg.clusters; ++c) {
      const double d = dtw_normalised(
          series[i], sample[static_cast<std::size_t>(km.medoids[static_cast<std::size_t>(c)])],
          cfg.band_fraction);
      if (d < best) best = d, label[i] = c;
    }
  }
  const auto t1 = std::chrono::steady_clock::now();

  // 3. windows by the cluster of their current frame's gesture; one GMM per cluster
  std::vector<std::vector<int>> windows(static_cast<std::size_t>(cfg.clusters));
  for (std::size_t i = 0; i < data.windows.size(); ++i) {
    const WindowRef& w = data.windows[i];
    const int g = gesture_of[static_cast<std::size_t>(w.seq)]
                            [static_cast<std::size_t>(w.start + kObserved - 1)];
    if (g >= 0)
      windows[static_cast<std::size_t>(label[static_cast<std::size_t>(g)])].push_back(
          static_cast<int>(i));
  }
  std::size_t labelled = 0;
  for (const auto& v : windows) labelled += v.size();
  if (labelled == 0) throw SkeletonError("gesture forecaster: no window lies in a gesture");
  std::unique_ptr<GestureForecaster> out(new GestureForecaster());
  out->codec_ = codec;
  out->cfg_ = cfg;
  const int din = codec->input_dim();
  for (int c = 0; c < cfg.clusters; ++c) {
    auto& idx = windows[static_cast<std::size_t>(c)];
    const int components =
        std::min<int>(cfg.components_per_cluster, static_cast<int>(idx.size()) / 20);
    rep.windows_per_cluster.push_back(static_cast<int>(idx.size()));
    if (components < 1) continue;  // too rare to model: its windows go to the other clusters
    std::shuffle(idx.begin(), idx.end(), rng);
    const double share = static_cast<double>(idx.size()) / static_cast<double>(labelled);
    if (static_cast<int>(idx.size()) > cfg.max_windows_per_cluster)
      idx.resize(static_cast<std::size_t>(cfg.max_windows_per_cluster));
    const Eigen::Index dout = static_cast<Eigen::Index>(pcs) * codec->config().output_dct;
    Eigen::MatrixXd X(static_cast<Eigen::Index>(idx.size()), din + dout);
    for (std::size_t r = 0; r < idx.size(); ++r) {
      const Pose* h = data.history(data.windows[static_cast<std::size_t>(idx[r])]);
      X.row(static_cast<Eigen::Index>(r)) << codec->input_features(h).transpose(),
          codec->output_features(h[kObserved - 1], h + kObserved).transpose();
    }
    EmConfig em;
    em.components = components;
    em.max_iterations = cfg.em_iterations;
    em.reg = cfg.reg;
    em.seed = cfg.seed + static_cast<std::uint64_t>(c);
    out->gmr_.emplace_back(fit_gmm(X, em).gmm, din);
    out->log_prior_.push_back(std::log(share));
  }
  if (out->gmr_.empty())
    throw SkeletonError("gesture forecaster: every cluster has fewer than 20 windows");
  const auto t2 = std::chrono::steady_clock::now();
  rep.seconds_clustering = std::chrono::duration<double>(t1 - t0).count();
  rep.seconds_em = std::chrono::duration<double>(t2 - t1).count();
  if (report) *report = rep;
  return out;
}

Forecast GestureForecaster::predict(const Pose* history) const {
  const Eigen::VectorXd x = codec_->input_features(history);
  const std::size_t n = gmr_.size();
  std::vector<Eigen::VectorXd> m(n);
  std::vector<double> log_r(n);
  for (std::size_t c = 0; c < n; ++c) {
    double log_p = 0;
    m[c] = gmr_[c].predict(x, nullptr, &log_p);
    log_r[c] = log_prior_[c] + log_p;
  }
  const double mx = *std::max_element(log_r.begin(), log_r.end());
  std::vector<double> r(n);
  double total = 0;
  for (std::size_t c = 0; c < n; ++c) total += r[c] = std::exp(log_r[c] - mx);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(m[0].size());
  for (std::size_t c = 0; c < n; ++c) mean += (r[c] / total) * m[c];
  const Pose& current = history[kObserved - 1];
  Forecast f;
  f.mean = codec_->decode(current, mean);
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(cfg_.hypotheses), n);
  std::partial_sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(k), idx.end(),
                    [&](std::size_t a, std::size_t b) { return r[a] > r[b]; });
  double top = 0;
  for (std::size_t i = 0; i < k; ++i) top += r[idx[i]];
  for (std::size_t i = 0; i < k; ++i) {
    f.hypotheses.push_back(codec_->decode(current, m[idx[i]]));
    f.probabilities.push_back(r[idx[i]] / top);
  }
  return f;
}

}  // namespace harc::skeleton
