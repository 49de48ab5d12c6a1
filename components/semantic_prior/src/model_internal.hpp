#pragma once
// Internal to the models library (model.cpp, train.cpp): the libtorch networks behind
// PriorModel. Not installed, never included by the core or the component.
#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>

#include "harc/semantic_prior/model.hpp"

namespace harc::semantic_prior::internal {

/// The three prior heads' outputs, each B x 1 x S x S: occupancy normalised over each crop
/// (softmax), stop in [0, 1], speed >= 0.
struct PriorTensors {
  torch::Tensor occupancy, stop, speed;
};

/// Every network: one-hot input B x C x S x S in, priors out; the MAE path reconstructs masked
/// patches' class logits (B x C x S x S) and says which pixels were masked (B x 1 x S x S, 1 =
/// masked).
struct NetImpl : torch::nn::Module {
  virtual PriorTensors forward_priors(const torch::Tensor& onehot) = 0;
  /// Inference from class indices (B x S x S, uint8, each < classes): the same priors as
  /// forward_priors(one_hot(labels)); the ViT overrides it to skip the one-hot tensor.
  virtual PriorTensors predict_priors(const torch::Tensor& labels, int classes);
  struct Reconstruction {
    torch::Tensor logits, masked;
  };
  /// Only the ViT: @pre mask_ratio in [0, 1).
  virtual Reconstruction forward_reconstruction(const torch::Tensor& onehot, double mask_ratio);
};

/// Class indices (B x S x S, uint8) -> one-hot float B x C x S x S.
/// @throws harc::InvalidArgument for an index >= classes.
torch::Tensor one_hot(const torch::Tensor& labels, int classes);
/// A CropBatch as a B x S x S uint8 tensor (a copy).
torch::Tensor to_tensor(const CropBatch& crops);

}  // namespace harc::semantic_prior::internal

namespace harc::semantic_prior {

struct PriorModel::Impl {
  Impl(const ModelConfig& c, std::shared_ptr<internal::NetImpl> n) : cfg(c), net(std::move(n)) {}
  ModelConfig cfg;
  std::shared_ptr<internal::NetImpl> net;
  std::mutex mode_mutex;  ///< guards net's train/eval switch in predict()
};

}  // namespace harc::semantic_prior
