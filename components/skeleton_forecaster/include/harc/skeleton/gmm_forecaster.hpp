#pragma once
// The thesis's clustering forecaster (§5.3.1), made fast:
//  1. training windows are balanced over gestures found by hand-speed segmentation;
//  2. per-frame PCA of root-relative poses to `pose_components` (thesis: 10);
//  3. input x_I = [current pose in PCA space; first `input_dct` DCT coefficients of the 11
//     earlier frames relative to it]; output x_O = first `output_dct` DCT coefficients of the
//     60 future PCA-space displacements from the current pose;
//  4. a GMM (thesis: 100 components) on [x_I; x_O], EM initialised by K-means on the
//     features (default: best on validation data) or, as the thesis does, by a DTW K-means
//     (Sakoe-Chiba band, DBA barycentres) over the windows' PCA trajectories so that one
//     component holds one path at several speeds (`init = kDtwKMeans`), or randomly;
//  5. at run time GMR gives E[x_O | x_I] and, per component, m_k with weight h_k: the
//     `hypotheses` most responsible components are the K hypotheses, probabilities h_k
//     renormalised over them.
// Familiarity: log p(x_I) / d_I under the mixture's input marginal (gmr.hpp), in nats per input
// dimension; low values flag input unlike the training data (guarded_forecaster.hpp uses it).
// Model file: binary, little-endian, magic "HARCGMMF", version 3 (reads 1 and 2), layout
// "kinect_v2_25", window sizes, config (version 3: + canonical_yaw), PCA, DCT sizes, mixture
// (float64), then (version ≥ 2) the familiarity guard. Loading checks all of it.
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include "harc/skeleton/dct.hpp"
#include "harc/skeleton/forecaster.hpp"
#include "harc/skeleton/gmm.hpp"
#include "harc/skeleton/gmr.hpp"
#include "harc/skeleton/pca.hpp"
#include "harc/skeleton/segmentation.hpp"

namespace harc::skeleton {

enum class ClusterInit { kRandom, kKMeans, kDtwKMeans };
const char* to_string(ClusterInit i);
/// "random" | "kmeans" | "dtw_kmeans". @throws SkeletonError otherwise.
ClusterInit parse_cluster_init(const std::string& s);

struct GmmForecasterConfig {
  int pose_components = 10;  ///< PCA components per frame (thesis 10)
  int clusters = 100;        ///< GMM components (thesis 100)
  int input_dct = 2;         ///< DCT coefficients of the observed motion per PCA component
  int output_dct = 6;        ///< DCT coefficients of the future motion per PCA component
  double reg = 1e-2;  ///< covariance regularisation, relative to the mean variance (validated)
  ClusterInit init =
      ClusterInit::kKMeans;       // chosen on validation data (docs/skeleton_forecaster.md)
  int dtw_band = 2;               ///< Sakoe-Chiba radius, in subsampled frames
  int dtw_subsample = 3;          ///< DTW series take every n-th frame of the 72-frame window
  int max_windows = 6000;         ///< training windows kept (gesture-balanced sample)
  bool balance_segments = false;  ///< gesture-balanced sampling (lost 2.5 mm on validation: off)
  int em_iterations = 60;
  int hypotheses = 3;  ///< K hypotheses published
  /// Features in the body-centred frame: every window is turned about z (around the root) so
  /// that the current pose's left→right axis (shoulders + hips) is +x; forecasts are turned
  /// back. Makes the features independent of the camera's yaw (issue 19: layouts and cameras
  /// differ per workcell). Model files of version < 3 have it off.
  bool canonical_yaw = true;
  std::uint64_t seed = 1;
  SegmentationConfig segmentation{};
};

/// When to distrust the GMM and blend towards a damped velocity (calibrated on validation
/// subjects, see calibrate_guard in guarded_forecaster.hpp). Familiarity f: the GMM's weight is
/// w = clamp((f − no_trust) / (full_trust − no_trust), 0, 1).
struct FamiliarityGuard {
  bool enabled = false;
  double full_trust = 0.0;  ///< f at or above which the GMM alone is used
  double no_trust = -1.0;   ///< f at or below which only the fallback is used
  int fallback_span = 5;    ///< DampedVelocity span
  double fallback_tau = 0;  ///< DampedVelocity τ, frames
};

struct GmmTrainReport {
  int windows_available = 0, windows_used = 0, segments = 0;
  double pca_kept_variance = 0.0;
  int em_iterations = 0;
  double mean_log_likelihood = 0.0;
  double seconds_init = 0.0, seconds_em = 0.0;
};

class GmmForecaster final : public Forecaster {
 public:
  /// @throws SkeletonError for an empty training set, too few windows for the clusters, or a
  ///         config out of range (message names the field).
  static std::unique_ptr<GmmForecaster> train(const Dataset& data, const GmmForecasterConfig& cfg,
                                              GmmTrainReport* report = nullptr);
  /// @throws SkeletonError for another magic, version, layout, window size, truncated data or
  ///         non-finite parameters.
  static std::unique_ptr<GmmForecaster> load(const std::string& path);
  static std::unique_ptr<GmmForecaster> read(std::istream& in,
                                             const std::string& source = "<stream>");
  void save(const std::string& path) const;
  void write(std::ostream& out) const;

  std::string name() const override { return "gmm"; }
  Forecast predict(const Pose* history) const override;

  const GmmForecasterConfig& config() const { return cfg_; }
  const Gmm& mixture() const { return gmm_; }
  /// Input features x_I of a history (exposed for tests, the ablation and the kNN baseline).
  Eigen::VectorXd input_features(const Pose* history) const;
  /// Output features x_O of `future` (kHorizon poses) relative to `current`.
  Eigen::VectorXd output_features(const Pose& current, const Pose* future) const;
  /// kHorizon poses from output features (current + decoded displacement).
  std::vector<Pose> decode(const Pose& current, const Eigen::VectorXd& x_out) const;
  /// log p(x_I) / d_I of the history's input features (nats per dimension).
  double familiarity(const Pose* history) const;
  /// predict() and the familiarity of the same history in one pass.
  Forecast predict(const Pose* history, double* familiarity) const;
  int input_dim() const { return cfg_.pose_components * (1 + cfg_.input_dct); }

  const FamiliarityGuard& guard() const { return guard_; }
  void set_guard(const FamiliarityGuard& g) { guard_ = g; }

 private:
  GmmForecaster(GmmForecasterConfig cfg, Pca pca, Gmm gmm);

  GmmForecasterConfig cfg_;
  Pca pca_;
  Gmm gmm_;
  Eigen::MatrixXd in_basis_, out_basis_;  // DCT bases (11 × c_in, 60 × c_out)
  std::unique_ptr<Gmr> gmr_;
  FamiliarityGuard guard_;
};

}  // namespace harc::skeleton
