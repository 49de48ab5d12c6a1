#pragma once
// Every forecasting method by name, so that the evaluator and the component serve any of them.
#include <memory>
#include <string>

#include "harc/skeleton/forecaster.hpp"

namespace harc::skeleton {

/// The component's default configuration (the method that won on the workcell data's
/// cross-layout test split, docs/skeleton_forecaster.md) and its committed model file name.
inline constexpr const char* kDefaultMethod = "knn_guarded";

/// The committed model file of `method` in `model_dir`; empty for methods without a model.
std::string default_model_path(const std::string& method, const std::string& model_dir);

/// @param method "zero_velocity" | "constant_velocity" | "gmm" | "gmm_guarded" (the GMM with
///        its familiarity guard and damped-velocity fallback) | "knn" | "knn_guarded" (the kNN
///        lookup, guarded by its codec GMM) | "dct_mlp"
/// @param model_path the model file of the learned methods (ignored by the baselines)
/// @param threads libtorch threads for "dct_mlp"
/// @throws SkeletonError for an unknown method or a bad model file (message names both).
std::unique_ptr<Forecaster> make_forecaster(const std::string& method,
                                            const std::string& model_path, int threads = 1);

}  // namespace harc::skeleton
