#pragma once
// Training Net1 and Net2 (maneuver_nets.hpp) with libtorch — the only part of the walker
// arbitration that links it (library harc::walker_arbitration_dl; no torch header here).
//
// Thesis §4.4: Adam, lr 1e-3, batch 64, 80/20 split (by path: whole paths go to validation
// until it holds 20 % of the segments, so that no validation segment overlaps a training one;
// segments without a path are split one by one); here with early stopping on the
// validation loss (at most max_epochs; stop after `patience` epochs without improvement, keep
// the best epoch's weights). Net1 is trained first, as an autoencoder (MSE on the normalised
// features); Net2 then on the latent codes of the frozen encoder (cross-entropy); finally both
// together (cross-entropy + reconstruction MSE), so that the 5 latent values carry the turn in
// a form the single linear layer of Net2 separates — alone, Net2 on the reconstruction latent
// stays near the thesis's 77–84 %.
// Deterministic: torch::manual_seed(seed), one thread, batches drawn by a seeded generator, so
// the same segments and options give the same weights bit for bit.

#include <array>
#include <cstdint>
#include <ostream>
#include <vector>

#include "harc/walker_arbitration/maneuver_nets.hpp"
#include "harc/walker_arbitration/path_dataset.hpp"

namespace harc::walker_arbitration {

struct TrainOptions {
  int max_epochs = 300;
  int patience = 20;
  int batch_size = 64;
  double learning_rate = 1e-3;
  double validation_fraction = 0.2;
  std::uint64_t seed = 1;
  std::ostream* progress = nullptr;  ///< one line per epoch: losses, best, ETA
};

using ConfusionMatrix = std::array<std::array<int, kManeuverCount>, kManeuverCount>;

/// Validation figures, computed with the Eigen forward pass the controller runs.
struct ValidationReport {
  std::size_t train_count = 0, validation_count = 0;
  int net1_epochs = 0, net1_best_epoch = 0, net2_epochs = 0, net2_best_epoch = 0;
  int joint_epochs = 0, joint_best_epoch = 0;
  double net1_validation_mse = 0.0;  ///< before the joint phase, normalised units
  /// Net1 reconstruction RMSE per feature channel (x, y, cos θ, sin θ, κ), feature units.
  std::array<double, kFeatureChannels> net1_rmse{};
  ConfusionMatrix confusion{};                          ///< [true class][predicted class]
  std::array<double, kManeuverCount> class_accuracy{};  ///< recall per true class
  double mean_accuracy = 0.0;  ///< mean of class_accuracy (Table 4.2's "mean")
  double accuracy = 0.0;       ///< correct / all
  double seconds = 0.0;
};

struct TrainedNets {
  ManeuverNets nets;
  ValidationReport report;
};

/// @throws InvalidArgument for bad options or fewer than 10 segments.
TrainedNets train_maneuver_nets(const std::vector<LabelledSegment>& segments,
                                const TrainOptions& options = {});

/// Net2's probabilities and Net1's latent by libtorch's modules with `nets`' weights (to check
/// the Eigen forward pass against).
ManeuverProbabilities torch_classify(const ManeuverNets& nets, const SegmentFeatures& features);
Latent torch_encode(const ManeuverNets& nets, const SegmentFeatures& features);

/// Evaluates `nets` (the Eigen path) on labelled segments: confusion, accuracies, RMSE.
ValidationReport evaluate_maneuver_nets(const ManeuverNets& nets,
                                        const std::vector<LabelledSegment>& segments);

}  // namespace harc::walker_arbitration
