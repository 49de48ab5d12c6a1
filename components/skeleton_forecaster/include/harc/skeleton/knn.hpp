#pragma once
// k-nearest-neighbour lookup baseline: the forecast is the mean future of the k training windows
// whose GMM input features x_I (gmm_forecaster.hpp: current pose in PCA space + DCT of the
// observed motion), standardised per dimension, are closest in Euclidean distance; futures are
// stored as the GMM's output features x_O and decoded from the query's current pose. K = 1.
// Cost per query: N·d_I multiply-adds (N stored windows) — a brute-force scan.
// Model file: the codec's GMM model file (gmm_forecaster.hpp, with its familiarity guard), then
// magic "HARCKNNF", version 1, k, N, d_I, d_O, the standardisation (float64), inputs and outputs
// (float32). Loading checks all of it.
#include <iosfwd>
#include <memory>
#include <string>

#include "harc/skeleton/gmm_forecaster.hpp"

namespace harc::skeleton {

class KnnForecaster final : public Forecaster {
 public:
  /// @param codec the GMM whose features are used (shared, not copied)
  /// @param train every window of `train` is stored
  /// @throws SkeletonError for k < 1 or an empty training set.
  KnnForecaster(std::shared_ptr<const GmmForecaster> codec, const Dataset& train, int k);
  std::string name() const override { return "knn"; }
  Forecast predict(const Pose* history) const override;
  /// Novelty of a history: mean Euclidean distance of its standardised x_I to its k nearest
  /// stored windows, divided by √d_I (so ≈ 1 for a typical in-distribution query far from its
  /// neighbours' spread; grows with how unlike the training windows it is).
  double neighbour_distance(const Pose* history) const;
  void set_k(int k);
  int k() const { return k_; }
  int stored() const { return static_cast<int>(x_.cols()); }
  const std::shared_ptr<const GmmForecaster>& codec() const { return codec_; }

  /// @throws SkeletonError for another magic or version, inconsistent sizes, truncation or
  ///         non-finite values (message names the file).
  static std::unique_ptr<KnnForecaster> load(const std::string& path);
  static std::unique_ptr<KnnForecaster> read(std::istream& in, const std::string& source);
  void save(const std::string& path) const;
  void write(std::ostream& out) const;

 private:
  KnnForecaster() = default;
  std::shared_ptr<const GmmForecaster> codec_;
  Eigen::MatrixXd x_;      // d_I × N standardised inputs, one column per stored window
  Eigen::MatrixXd y_;      // d_O × N outputs
  Eigen::VectorXd norm2_;  // ‖x_i‖² per stored window
  Eigen::VectorXd mean_, inv_std_;
  int k_ = 1;
};

}  // namespace harc::skeleton
