#pragma once
// Whole-map inference (thesis ch. 3): the map is cut into overlapping crops (origins every
// `stride` px along each axis, plus one flush with the far border so every pixel is covered),
// each crop is predicted, and each prior of a pixel is the mean over all crops containing it.
// The occupancy map is then normalised to sum 1 over the map (a likelihood, like the ground
// truth). A map narrower or shorter than a crop is padded by repeating its border pixels.
// libtorch-free: the predictor is any function from crops to priors (PriorModel::predict, or an
// identity stand-in in tests) that answers each crop from that crop alone.
//
// Two ways to do less work, neither changing what is computed beyond float rounding (measured:
// docs/semantic_prior.md, "Whole-map inference speed"):
//  - crops of one class throughout are predicted once per class and the answer added at each
//    of their origins (a predictor answers identical crops identically);
//  - the crops are split over `workers` threads, each calling the predictor (which must then be
//    thread-safe, as PriorModel::predict is) and summing into its own buffers; the buffers are
//    added in worker order, so the result does not depend on the threads' timing.
#include <harc/base/error.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "harc/semantic_prior/grid.hpp"
#include "harc/semantic_prior/model.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {

/// The three priors over a whole map, each of the map's size.
struct PriorMaps {
  FloatGrid occupancy;  ///< sums to 1 over the map
  FloatGrid stop;       ///< [0, 1]
  FloatGrid speed;      ///< m/s
};

constexpr int kMaxInferenceWorkers = 16;

struct InferenceConfig {
  int crop = 64;    ///< crop side, px (the model's)
  int stride = 32;  ///< px between crop origins, 1..crop
  int batch = 32;   ///< crops per predictor call, >= 1
  int workers = 1;  ///< threads the crops are split over, 1..16 (1: the calling thread only)
  bool share_uniform_crops = true;  ///< predict a crop of one class throughout once per class
};

using CropPredictor = std::function<PriorCrops(const CropBatch&)>;

/// Crop origins along an axis of `size` px: 0, stride, 2 stride, ... and size - crop; {0} when
/// size <= crop. @throws harc::InvalidArgument unless size, crop >= 1 and 1 <= stride <= crop.
std::vector<int> crop_origins(int size, int crop, int stride);

/// The crop of `map` at (row0, col0), border pixels repeated outside the map.
void extract_crop(const SemanticMap& map, int row0, int col0, int crop, std::uint8_t* out);

/// @throws harc::InvalidArgument for an invalid map (validate()), a bad config, or a
/// predictor answering with another crop count or size; whatever the predictor throws (on
/// any worker) is rethrown here after every worker has stopped.
PriorMaps predict_map(const SemanticMap& map, const CropPredictor& predict,
                      const InferenceConfig& cfg);

/// The same with a model; cfg.crop is taken from the model, and a 9-class model sees the map
/// folded by to_nine_classes().
PriorMaps predict_map(const SemanticMap& map, const PriorModel& model, InferenceConfig cfg);

/// What predict_map throws when `abandon` was set: a server shutting down gives up a running
/// inference at the next crop batch instead of waiting for the whole map.
class InferenceAbandoned : public Error {
 public:
  InferenceAbandoned() : Error("inference abandoned") {}
  ~InferenceAbandoned() override;
};

/// predict_map with a model, checking `abandon` before each batch of cfg.batch crops.
/// @throws InferenceAbandoned once `abandon` is true; otherwise as above.
PriorMaps predict_map(const SemanticMap& map, const PriorModel& model, InferenceConfig cfg,
                      const std::atomic<bool>& abandon);

}  // namespace harc::semantic_prior
