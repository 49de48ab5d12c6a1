#pragma once
// Every forecasting method by name, so that the evaluator and the component serve any of them.
#include <memory>
#include <string>

#include "harc/skeleton/forecaster.hpp"

namespace harc::skeleton {

/// @param method "zero_velocity" | "constant_velocity" | "gmm" | "dct_mlp"
/// @param model_path the model file for "gmm" and "dct_mlp" (ignored by the baselines)
/// @param threads libtorch threads for "dct_mlp"
/// @throws SkeletonError for an unknown method or a bad model file (message names both).
std::unique_ptr<Forecaster> make_forecaster(const std::string& method,
                                            const std::string& model_path, int threads = 1);

}  // namespace harc::skeleton
