#pragma once
// Net1 and Net2 of the behavioural map (thesis §4.4, Fig. 4.4) as plain weights, their
// forward pass (Eigen; no libtorch here, the trainer lives in harc::walker_arbitration_dl),
// and their file.
//
// Net1, an autoencoder of the 60 segment features (maneuver.hpp, channel-major 5 × 12):
//   encoder: x̂ = (x − mean_c)/scale_c per channel; 3 × [Conv1d k = 3, padding 1, ReLU]
//            5 → 8 → 16 → 16 channels over the 12 positions; flatten (channel-major, 192);
//            3 × Linear 192 → 32 → 16 → 5 (ReLU, ReLU, none) = the latent z;
//   decoder: the mirror, Linear 5 → 16 → 32 → 192 (ReLU ×3), 3 × Conv1d 16 → 16 → 8 → 5
//            (ReLU, ReLU, none), then x = x̂ · scale_c + mean_c.
// Net2: Linear 5 → 3 on z, softmax: P(Left), P(Right), P(Straight) (Maneuver order).
//
// File: text, the first line `harc-maneuver-nets 1`, then per tensor a line
// `tensor NAME D1 [D2 [D3]]` and a line of its D1·D2·D3 values (float, "%.9g": exact).
// The tensors are those of kManeuverNetTensors, in that order, with those shapes (PyTorch's
// layouts: Conv1d weight [out, in, 3], Linear weight [out, in]). Anything else is a
// harc::ConfigError "file:line: why".

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "harc/walker_arbitration/maneuver.hpp"

namespace harc::walker_arbitration {

constexpr int kLatentSize = 5;
constexpr int kConvKernel = 3;
constexpr std::array<int, 4> kEncoderChannels = {kFeatureChannels, 8, 16, 16};
constexpr std::array<int, 4> kEncoderWidths = {16 * kSegmentSamples, 32, 16, kLatentSize};
constexpr int kNetFileVersion = 1;

/// Weights [out][in][k] (Conv1d) or [out][in] (Linear), row-major, and the bias [out].
struct Layer {
  int in = 0, out = 0, kernel = 1;  ///< kernel 1: a Linear layer
  std::vector<float> weight;
  std::vector<float> bias;
};

struct ManeuverNets {
  std::array<float, kFeatureChannels> feature_mean{};
  std::array<float, kFeatureChannels> feature_scale{1, 1, 1, 1, 1};
  std::array<Layer, 3> encoder_conv, encoder_fc, decoder_fc, decoder_conv;
  Layer classifier;  ///< Net2

  /// Zero weights of the right shapes (the trainer fills them).
  static ManeuverNets zeros();
};

/// Tensor names in file order (layer weight and bias names: "<layer>.weight", ".bias").
extern const std::array<const char*, 13> kManeuverNetLayers;

using Latent = std::array<float, kLatentSize>;
using ManeuverProbabilities = std::array<double, kManeuverCount>;

Latent encode(const ManeuverNets& nets, const SegmentFeatures& features);
/// The decoder's reconstruction, in feature units (for Net1's RMSE).
SegmentFeatures decode(const ManeuverNets& nets, const Latent& latent);
ManeuverProbabilities classify_latent(const ManeuverNets& nets, const Latent& latent);

std::string format_maneuver_nets(const ManeuverNets& nets);
/// @throws ConfigError "name:line: why".
ManeuverNets parse_maneuver_nets(const std::string& text, const std::string& name);
/// @throws IoError when the file cannot be written.
void write_maneuver_nets(const ManeuverNets& nets, const std::string& path);
/// @throws ConfigError (file:line), IoError/FormatError (read_file, 16 MiB).
ManeuverNets read_maneuver_nets(const std::string& path);

/// The controller's classifier: Net1's encoder then Net2, in Eigen, no allocation per call.
class NetManeuverClassifier final : public ManeuverClassifier {
 public:
  explicit NetManeuverClassifier(ManeuverNets nets);
  static std::unique_ptr<NetManeuverClassifier> load(const std::string& path);
  ManeuverProbabilities classify(const SegmentFeatures& features) const override;
  const ManeuverNets& nets() const { return nets_; }

 private:
  ManeuverNets nets_;
};

}  // namespace harc::walker_arbitration
