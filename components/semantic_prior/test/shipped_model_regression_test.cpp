// The shipped model's whole-map priors stay what the original implementation computed (the
// one-hot tensor through the patch-embedding convolution, before the embedding-bag fast path):
// test/data/campus_demo_*_every4.npy hold every 4th row and column of the priors that
// `semantic_prior_predict --map maps/campus_demo.yaml --stride 32` wrote at commit b24cba1.
// Stop and speed agree within 1e-5 absolute; the occupancy (values 5e-7..1.3e-3) within 1e-5
// relative per cell (floor: the map's mean cell). The differences are float rounding of
// the BLAS's reduction order (its thread count changes it). Retraining the shipped
// model changes these files: regenerate them with the command above (and the subsampling).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "harc/semantic_prior/inference.hpp"
#include "harc/semantic_prior/model.hpp"
#include "harc/semantic_prior/npy.hpp"
#include "harc/semantic_prior/semantic_map.hpp"

namespace harc::semantic_prior {
namespace {

const std::string kDir = HARC_SEMANTIC_PRIOR_SOURCE_DIR;
constexpr int kEvery = 4;

/// Largest |got - want| / max(|want|, floor) over the subsample; expected <= tolerance.
void expect_subsample_near(const FloatGrid& got, const std::string& name, double floor,
                           double tolerance) {
  const FloatGrid want = read_npy(kDir + "/test/data/campus_demo_" + name + "_every4.npy");
  ASSERT_EQ(want.height * kEvery, got.height) << name;
  ASSERT_EQ(want.width * kEvery, got.width) << name;
  double worst = 0.0;
  for (int r = 0; r < want.height; ++r)
    for (int c = 0; c < want.width; ++c) {
      const double g = got.values[static_cast<std::size_t>(r * kEvery) * got.width + c * kEvery];
      const double w = want.values[static_cast<std::size_t>(r) * want.width + c];
      worst = std::max(worst, std::abs(g - w) / std::max(std::abs(w), floor));
    }
  EXPECT_LE(worst, tolerance) << name;
  std::printf("%s: largest difference from the original implementation %.3g\n", name.c_str(),
              worst);
}

TEST(ShippedModel, WholeMapPriorsEqualTheOriginalImplementation) {
  const SemanticMap map = read_semantic_map(kDir + "/maps/campus_demo.yaml");
  const PriorModel model = PriorModel::load(kDir + "/models/model.pt");
  // The original's way (one thread, 32 crops a call, every crop predicted) and the server's
  // (crops over two threads, 64 a call, uniform crops once per class).
  for (const auto& [workers, batch, share] : {std::tuple{1, 32, false}, std::tuple{2, 64, true}}) {
    SCOPED_TRACE(::testing::Message()
                 << workers << " workers, batch " << batch << ", sharing " << share);
    InferenceConfig cfg;
    cfg.stride = 32;
    cfg.workers = workers;
    cfg.batch = batch;
    cfg.share_uniform_crops = share;
    const PriorMaps p = predict_map(map, model, cfg);
    expect_subsample_near(p.occupancy, "occupancy", 1.0 / static_cast<double>(map.cells.size()),
                          1e-5);
    expect_subsample_near(p.stop, "stop", 1.0, 1e-5);
    expect_subsample_near(p.speed, "speed", 1.0, 1e-5);
  }
}

}  // namespace
}  // namespace harc::semantic_prior
