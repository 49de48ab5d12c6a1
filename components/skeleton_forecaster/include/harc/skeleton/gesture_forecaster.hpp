#pragma once
// The thesis's clustering method at full strength (§5.3.1, Fig. 5.1–5.2; issue 19 item 2):
//  1. every training sequence is cut into gestures at hand-speed minima (segmentation.hpp,
//     with hysteresis);
//  2. each gesture becomes a variable-length series of per-frame PCA coordinates (the codec
//     GMM's PCA, subsampled) and the gestures are clustered by DTW k-medoids (dtw.hpp) with a
//     Sakoe-Chiba radius of `band_fraction` × the longer gesture around the scaled diagonal,
//     so one cluster holds one path at the generator's 0.75–1.35 × speed spread;
//  3. each training window is labelled with the cluster of the gesture its current frame lies
//     in, and per cluster c a GMM on [x_I; x_O] (the codec's features, gmm_forecaster.hpp)
//     gives a GMR: m_c(x_I) = Σ_k h_ck m_ck(x_I);
//  4. at run time the cluster responsibility is r_c ∝ π_c p_c(x_I) (π_c: the cluster's share of
//     training windows, p_c: its GMM's input marginal); the mean is Σ_c r_c m_c and the K
//     hypotheses are the K most responsible clusters' m_c with r_c renormalised over them.
// The model lives in memory (trained by skeleton_evaluate --gesture 1); it has no file format.
#include <memory>
#include <string>
#include <vector>

#include "harc/skeleton/gmm_forecaster.hpp"

namespace harc::skeleton {

struct GestureForecasterConfig {
  int clusters = 8;                ///< gesture clusters (DTW k-medoids)
  int components_per_cluster = 6;  ///< GMM components per cluster (at most; fewer if small)
  // 8 × 6: the best of {4, 8, 16} × {6, 12, 25} on the seed-7 validation subjects
  double band_fraction = 0.3;    ///< Sakoe-Chiba radius / longer gesture's frames
  int dtw_subsample = 3;         ///< gesture series take every n-th frame
  int max_gesture_frames = 150;  ///< longer gestures (idle) are cut to their first 5 s
  int max_gestures = 1500;       ///< gestures clustered (random sample; the rest assigned)
  int kmedoid_iterations = 8;
  int max_windows_per_cluster = 1500;
  double reg = 1e-2;  ///< covariance regularisation (as GmmForecasterConfig::reg)
  int em_iterations = 60;
  int hypotheses = 3;
  std::uint64_t seed = 1;
  SegmentationConfig segmentation{};
};

struct GestureTrainReport {
  int gestures = 0, gestures_clustered = 0;
  double mean_gesture_s = 0;
  std::vector<int> windows_per_cluster;
  double seconds_clustering = 0, seconds_em = 0;
};

class GestureForecaster final : public Forecaster {
 public:
  /// @param codec the GMM whose PCA and features are used (shared, not copied)
  /// @throws SkeletonError for a config out of range (names the field), an empty training
  ///         set, or fewer gestures than clusters.
  static std::unique_ptr<GestureForecaster> train(std::shared_ptr<const GmmForecaster> codec,
                                                  const Dataset& data,
                                                  const GestureForecasterConfig& cfg,
                                                  GestureTrainReport* report = nullptr);
  std::string name() const override { return "gesture_gmm"; }
  Forecast predict(const Pose* history) const override;
  int clusters() const { return static_cast<int>(gmr_.size()); }

 private:
  GestureForecaster() = default;
  std::shared_ptr<const GmmForecaster> codec_;
  GestureForecasterConfig cfg_;
  std::vector<double> log_prior_;  // log π_c
  std::vector<Gmr> gmr_;           // one per cluster
};

}  // namespace harc::skeleton
