#include "harc/skeleton/forecaster_factory.hpp"

#include "harc/skeleton/dct_mlp.hpp"
#include "harc/skeleton/error.hpp"
#include "harc/skeleton/gmm_forecaster.hpp"

namespace harc::skeleton {

std::unique_ptr<Forecaster> make_forecaster(const std::string& method,
                                            const std::string& model_path, int threads) {
  if (method == "zero_velocity") return std::make_unique<ZeroVelocity>();
  if (method == "constant_velocity") return std::make_unique<ConstantVelocity>();
  if (method == "gmm") return GmmForecaster::load(model_path);
  if (method == "dct_mlp") return DctMlpForecaster::load(model_path, threads);
  throw SkeletonError("unknown forecasting method '" + method +
                      "' (zero_velocity | constant_velocity | gmm | dct_mlp)");
}

}  // namespace harc::skeleton
