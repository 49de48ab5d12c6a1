#pragma once
// Training of the prior networks as thesis ch. 3 describes it (libtorch in src/train.cpp only):
//   - loss: weighted sum of one MSE per prior,
//       L = w_occ * MSE(N q, N p) + w_stop * MSE_mask(stop) + w_speed * MSE_mask(speed [m/s]),
//     q, p the predicted and true occupancy of a crop (each summing to 1 over its N = S^2
//     pixels; scaling by N gives the occupancy term a per-pixel mean of 1, the scale of the
//     other two); crops with (almost) no occupancy leave the occupancy term out; stop and
//     speed are compared on the ground truth's mask only (cells with data, ground_truth.hpp);
//   - AdamW (weight decay 0.3 on weight matrices and kernels, none on biases, norms and
//     embeddings), learning rate warmed up linearly for `warmup_epochs` then cosine-decayed
//     to 0 at `epochs`;
//   - early stopping: after `patience` epochs without a lower validation loss; the weights of
//     the best epoch are the result (restore_best());
//   - augmentation: each training crop rotated by a random multiple of 90 deg and mirrored
//     with probability 1/2 (inputs and targets alike).
// MAE pre-training (Stage::kPretrain) uses the same optimiser and schedule on unlabelled crops;
// its loss is the cross-entropy of the reconstructed classes over the masked pixels only.
// Deterministic: the batch order of an epoch, the augmentation and the masks of a step are
// drawn from generators seeded by (seed, epoch) and (seed, step), so a run resumed from a
// checkpoint takes exactly the steps the uninterrupted run would have taken.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "harc/semantic_prior/dataset.hpp"
#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/model.hpp"

namespace harc::semantic_prior {

/// A map with its ground-truth priors (same size; an empty mask = data everywhere).
struct LabelledScene {
  SemanticMap map;
  ScenePriors priors;
};

/// Training crops and their targets; occupancy renormalised to sum 1 within each crop.
struct TrainingCrops {
  CropBatch inputs;
  PriorCrops targets;
  std::vector<std::uint8_t> mask;           ///< n * crop * crop: 1 = stop and speed known
  std::vector<std::uint8_t> has_occupancy;  ///< per crop: 0 when it held (almost) no mass
};

/// A crop holding less than this share of the occupancy a uniform map would put in it has no
/// occupancy target (renormalising the tails of the smoothing would amplify noise).
constexpr double kMinCropOccupancyShare = 0.01;

/// Crops of side `crop` at crop_origins(.., stride) of every scene.
/// @throws harc::InvalidArgument for a scene whose priors are not the map's size or a map
/// smaller than a crop.
TrainingCrops make_training_crops(const std::vector<LabelledScene>& scenes, int crop, int stride);
/// The unlabelled crops (MAE pre-training) of every map.
CropBatch make_unlabelled_crops(const std::vector<SemanticMap>& maps, int crop, int stride);

struct LossWeights {
  double occupancy = 1.0;
  double stop = 1.0;
  double speed = 1.0;
};

struct TrainConfig {
  int epochs = 100;  ///< upper bound; early stopping may end sooner
  int batch = 32;    ///< crops per step
  double lr = 1e-3;  ///< peak learning rate (after warm-up)
  double weight_decay = 0.3;
  int warmup_epochs = 5;  ///< thesis: 20 of 100
  int patience = 15;      ///< epochs without improvement before stopping
  bool augment = true;    ///< rotations and mirroring
  LossWeights weights;
  std::uint64_t seed = 1;
  int threads = 1;  ///< libtorch intra-op threads (process-wide)
};

/// @throws harc::ConfigError naming the field.
void validate(const TrainConfig& cfg);

enum class Stage { kPriors, kPretrain };

struct EpochReport {
  int epoch = 0;  ///< 1-based
  double train_loss = 0.0;
  double val_loss = 0.0;
  bool improved = false;  ///< a new best validation loss
};

struct Progress {
  int epoch = 0, epochs = 0;
  std::int64_t step = 0, total_steps = 0;
  double train_loss = 0.0;
  double elapsed_s = 0.0, eta_s = 0.0;
};

class Trainer {
 public:
  /// Prior training (semapp, semapp2, MAE fine-tuning). `model`, `train` and `val` must
  /// outlive the trainer. @throws harc::ConfigError / InvalidArgument for an empty set, crops
  /// of another size than the model's, or a bad config.
  Trainer(PriorModel& model, const TrainingCrops& train, const TrainingCrops& val,
          const TrainConfig& cfg);
  /// MAE pre-training (a ViT model; masks model.config().mask_ratio of the patches).
  Trainer(PriorModel& model, const CropBatch& train, const CropBatch& val, const TrainConfig& cfg);
  ~Trainer();

  /// One optimisation step on the next batch; returns its loss.
  double step();
  /// The remaining steps of the current epoch, then validation and early-stopping bookkeeping.
  EpochReport run_epoch();
  /// Runs epochs until finished(), calling `on_epoch` after each and `on_progress` every
  /// `progress_every` steps; writes `checkpoint` (when not empty) after every epoch; then
  /// restores the best weights. Returns every epoch's report (those of this call).
  std::vector<EpochReport> fit(const std::function<void(const EpochReport&)>& on_epoch = {},
                               const std::function<void(const Progress&)>& on_progress = {},
                               const std::string& checkpoint = "", int progress_every = 20);
  /// True after `epochs` epochs or `patience` epochs without improvement.
  bool finished() const;
  /// Mean loss over the validation set (no augmentation; fixed masks when pre-training).
  double validation_loss();
  /// Loads the best epoch's weights into the model (the current ones when none was validated).
  void restore_best();

  std::int64_t steps_done() const;
  std::int64_t steps_per_epoch() const;
  int epochs_done() const;
  int best_epoch() const;  ///< 1-based; 0 before the first validation
  double best_val_loss() const;
  /// The learning rate of step `step` (0-based) of the schedule.
  double learning_rate(std::int64_t step) const;

  /// Model, optimiser, counters and best weights, written to path.tmp then renamed (an
  /// interrupted run keeps its previous checkpoint). @throws harc::IoError.
  void save_checkpoint(const std::string& path) const;
  /// @throws harc::ConfigError for a missing file or one from another stage or architecture.
  void load_checkpoint(const std::string& path);

  struct State;

 private:
  std::unique_ptr<State> s_;
};

}  // namespace harc::semantic_prior
