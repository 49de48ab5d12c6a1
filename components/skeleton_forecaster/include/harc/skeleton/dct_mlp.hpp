#pragma once
// Deep baseline: a DCT-MLP in the manner of siMLPe (Guo et al., WACV 2023): the 12 observed
// root-relative frames are padded to 72 by repeating the last one, moved to the DCT domain,
// passed through a spatial FC, `blocks` residual temporal-FC + LayerNorm blocks and a spatial
// FC, and back; the padded input is added (so an untrained net predicts zero velocity) and
// frames 12..71 are the forecast. Loss: MPJPE plus velocity MPJPE. libtorch lives in the .cpp
// only. Model file: torch archive with a "meta" tensor (version 1, 25 joints, 12+60 frames,
// blocks) checked on load.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "harc/skeleton/forecaster.hpp"

namespace harc::skeleton {

struct DctMlpConfig {
  int blocks = 8;
  int epochs = 8;
  int batch = 128;
  double lr = 1e-3;  ///< Adam, cosine-decayed to lr/100
  double weight_decay = 1e-5;
  int threads = 2;  ///< libtorch intra-op threads (it starts with 1 on this machine)
  int max_train_windows = 30000;
  int max_val_windows = 3000;
  std::uint64_t seed = 1;
  /// Called after each epoch (1-based) with the training and validation MPJPE, mm.
  std::function<void(int, double, double)> on_epoch;
};

struct TrainCurve {
  std::vector<double> train_mpjpe_mm;  ///< mean training MPJPE over each epoch
  std::vector<double> val_mpjpe_mm;    ///< validation MPJPE after each epoch
  std::vector<double> seconds;         ///< cumulative training time
  int best_epoch = 0;                  ///< 1-based epoch kept (lowest validation MPJPE)
  std::int64_t parameters = 0;
};

class DctMlpForecaster final : public Forecaster {
 public:
  ~DctMlpForecaster() override;
  /// Trains on `train`, keeps the epoch with the best MPJPE on `val`.
  /// @throws SkeletonError for an empty training or validation set or a bad config.
  static std::unique_ptr<DctMlpForecaster> train(const Dataset& train, const Dataset& val,
                                                 const DctMlpConfig& cfg,
                                                 TrainCurve* curve = nullptr);
  /// @throws SkeletonError for a missing file, another version or layout.
  static std::unique_ptr<DctMlpForecaster> load(const std::string& path, int threads = 1);
  void save(const std::string& path) const;

  std::string name() const override { return "dct_mlp"; }
  Forecast predict(const Pose* history) const override;

  struct Impl;

 private:
  explicit DctMlpForecaster(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace harc::skeleton
