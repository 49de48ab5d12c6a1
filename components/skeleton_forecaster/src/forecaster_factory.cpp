#include "harc/skeleton/forecaster_factory.hpp"

#include "harc/skeleton/dct_mlp.hpp"
#include "harc/skeleton/error.hpp"
#include "harc/skeleton/gmm_forecaster.hpp"
#include "harc/skeleton/guarded_forecaster.hpp"
#include "harc/skeleton/knn.hpp"

namespace harc::skeleton {

std::string default_model_path(const std::string& method, const std::string& model_dir) {
  if (method == "gmm" || method == "gmm_guarded") return model_dir + "/gmm_default.bin";
  if (method == "knn" || method == "knn_guarded") return model_dir + "/knn_default.bin";
  if (method == "dct_mlp") return model_dir + "/dct_mlp_default.pt";
  return "";
}

std::unique_ptr<Forecaster> make_forecaster(const std::string& method,
                                            const std::string& model_path, int threads) {
  if (method == "zero_velocity") return std::make_unique<ZeroVelocity>();
  if (method == "constant_velocity") return std::make_unique<ConstantVelocity>();
  if (method == "gmm") return GmmForecaster::load(model_path);
  if (method == "gmm_guarded")
    return std::make_unique<GuardedForecaster>(
        std::shared_ptr<const GmmForecaster>(GmmForecaster::load(model_path)));
  if (method == "knn") return KnnForecaster::load(model_path);
  if (method == "knn_guarded")
    return std::make_unique<GuardedForecaster>(
        std::shared_ptr<const KnnForecaster>(KnnForecaster::load(model_path)));
  if (method == "dct_mlp") return DctMlpForecaster::load(model_path, threads);
  throw SkeletonError(
      "unknown forecasting method '" + method +
      "' (zero_velocity | constant_velocity | gmm | gmm_guarded | knn | knn_guarded | dct_mlp)");
}

}  // namespace harc::skeleton
