#pragma once
// The three prior networks of thesis ch. 3, behind one libtorch-free interface (libtorch lives
// in src/model.cpp only):
//   - kFcn: the semapp baseline (Rudenko et al. 2021), a fully convolutional encoder-decoder
//     of DenseNet-style blocks (a stride-4 stem, two 2x downsamplings, skip connections);
//   - kVit: semapp2, a ViT autoencoder: linear patch embedding + learned positional embedding,
//     `depth` pre-norm transformer blocks, a light decoder (`decoder_depth` blocks, 1 in the
//     thesis) and one linear projection per prior from each token back to its patch's pixels;
//   - kMae: MAE-semapp2, the same network pre-trained to reconstruct the classes of masked
//     patches (the encoder sees the visible patches only; the decoder gets the visible tokens
//     plus a shared mask token at every masked position, with positional embeddings).
// Input: a crop of class indices, one-hot encoded (13 classes, or the 9 of semapp). Output per
// crop, one head per prior: occupancy (softmax over the crop's pixels: sums to 1), stop
// probability (sigmoid, in [0, 1]) and mean speed (softplus, m/s, >= 0).
// A model file is a torch archive holding a "meta" tensor (format version, architecture) that
// load() checks, so a file of another version or architecture is a clear error.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace harc::semantic_prior {

enum class ModelKind { kFcn, kVit, kMae };

/// "fcn" | "vit" | "mae"; @throws harc::ConfigError for another name.
ModelKind parse_model_kind(const std::string& name);
std::string to_string(ModelKind kind);

struct ModelConfig {
  ModelKind kind = ModelKind::kVit;
  int classes = 13;  ///< 13, or 9 (the semapp classes 0-8)
  int crop = 64;     ///< crop side, px; a multiple of `patch` (ViT) or of 16 (FCN)
  // ViT / MAE
  int patch = 8;  ///< patch side, px
  int dim = 96;   ///< token width
  int depth = 4;  ///< encoder blocks
  int heads = 4;  ///< attention heads; divides dim
  int decoder_depth = 1;
  double mask_ratio = 0.75;  ///< MAE pre-training: fraction of patches hidden, [0, 0.75]
  // FCN: channel growth of the dense blocks (4 layers each) and of the stem.
  int fcn_growth = 24;
  int fcn_stem = 32;
};

/// @throws harc::ConfigError naming the offending field and value.
void validate(const ModelConfig& cfg);

/// n crops of side `crop`, row-major, one class index per pixel.
struct CropBatch {
  int n = 0;
  int crop = 0;
  std::vector<std::uint8_t> labels;  ///< n * crop * crop
};

/// The three priors for n crops of side `crop`, each n * crop * crop, row-major.
struct PriorCrops {
  int n = 0;
  int crop = 0;
  std::vector<float> occupancy;  ///< per crop: >= 0, sums to 1
  std::vector<float> stop;       ///< [0, 1]
  std::vector<float> speed;      ///< m/s, >= 0
};

/// Masked reconstruction of n crops: per pixel, the most likely class and whether its patch
/// was hidden from the encoder (1) or visible (0); each n * crop * crop, row-major.
struct Reconstruction {
  int n = 0;
  int crop = 0;
  std::vector<std::uint8_t> classes;
  std::vector<std::uint8_t> masked;
};

class PriorModel {
 public:
  /// A freshly initialised network (seeded: the same seed gives the same weights).
  /// @throws harc::ConfigError for an invalid config.
  PriorModel(const ModelConfig& cfg, std::uint64_t seed);
  ~PriorModel();
  PriorModel(PriorModel&&) noexcept;
  PriorModel& operator=(PriorModel&&) noexcept;

  /// Reads a model file; changes no process state (thread counts and allocator settings are
  /// the process owner's: inference_process.hpp).
  /// @throws harc::ConfigError naming the file for a missing, unreadable or foreign file.
  static PriorModel load(const std::string& path);
  /// @throws harc::IoError when the file cannot be written.
  void save(const std::string& path) const;

  /// Inference (no gradient, no masking). Safe to call from several threads at once (as
  /// predict_map's workers do) while no thread trains the model.
  /// @throws harc::InvalidArgument for a crop of another size or a class index >= classes.
  PriorCrops predict(const CropBatch& crops) const;

  /// MAE pre-training's task on `crops` (a ViT model): hides config().mask_ratio of each
  /// crop's patches (drawn from `seed`) and reconstructs them.
  /// @throws harc::InvalidArgument for an FCN model or a bad crop.
  Reconstruction reconstruct(const CropBatch& crops, std::uint64_t seed) const;

  const ModelConfig& config() const;
  std::int64_t parameter_count() const;

  struct Impl;  ///< the libtorch network; see src/model_internal.hpp
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  explicit PriorModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace harc::semantic_prior
