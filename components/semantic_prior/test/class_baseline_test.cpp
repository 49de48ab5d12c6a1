#include "harc/semantic_prior/class_baseline.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include "harc/semantic_prior/metrics.hpp"

using namespace harc::semantic_prior;

namespace {

/// A 4 × 8 map: walkway (class 0) in the left half, grass (3) in the right; people only on
/// the walkway, stopped a quarter of their time, at 1.2 m/s.
LabelledScene walkway_scene() {
  LabelledScene s;
  s.map.width = 8;
  s.map.height = 4;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 8; ++c) s.map.cells.push_back(c < 4 ? 0 : 3);
  }
  s.priors.occupancy = FloatGrid(4, 8);
  s.priors.stop = FloatGrid(4, 8);
  s.priors.speed = FloatGrid(4, 8);
  s.priors.mask.assign(32, 0);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      s.priors.occupancy.at(r, c) = 1.0F / 16.0F;
      s.priors.stop.at(r, c) = 0.25F;
      s.priors.speed.at(r, c) = 1.2F;
      s.priors.mask[static_cast<std::size_t>(r) * 8 + c] = 1;
    }
  }
  return s;
}

}  // namespace

TEST(ClassBaseline, LearnsPerClassMeansAndPredictsThemOnANewLayout) {
  const LabelledScene a = walkway_scene();
  const ClassMeanBaseline b = ClassMeanBaseline::fit({&a, &a});
  EXPECT_NEAR(b.occupancy_ratio()[0], 2.0, 1e-9);  // twice the uniform density
  EXPECT_NEAR(b.occupancy_ratio()[3], 0.0, 1e-9);
  EXPECT_NEAR(b.occupancy_ratio()[5], 1.0, 1e-9);  // never seen: average
  EXPECT_NEAR(b.stop()[0], 0.25, 1e-6);
  EXPECT_NEAR(b.speed()[0], 1.2, 1e-6);
  EXPECT_NEAR(b.speed()[3], 1.2, 1e-6);  // no data on grass: the overall mean

  // A mirrored layout: walkway on the right. Without smoothing the prediction is exact.
  LabelledScene mirrored = a;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 8; ++c)
      mirrored.map.cells[static_cast<std::size_t>(r) * 8 + c] = c >= 4 ? 0 : 3;
  }
  const ScenePriors p = b.predict(mirrored.map, 0.0);
  EXPECT_NEAR(p.occupancy.sum(), 1.0, 1e-6);
  EXPECT_NEAR(p.occupancy.at(0, 6), 1.0 / 16.0, 1e-6);
  EXPECT_NEAR(p.occupancy.at(0, 1), 0.0, 1e-9);
  EXPECT_NEAR(p.stop.at(2, 5), 0.25, 1e-6);
  // And it beats a uniform guess on the held-out layout.
  FloatGrid truth(4, 8);
  for (int r = 0; r < 4; ++r) {
    for (int c = 4; c < 8; ++c) truth.at(r, c) = 1.0F / 16.0F;
  }
  EXPECT_LT(kl_divergence(truth, p.occupancy), 1e-6);
  EXPECT_GT(kl_divergence(truth, FloatGrid(4, 8, 1.0F)), 0.5);
  EXPECT_THROW(ClassMeanBaseline::fit({}), harc::InvalidArgument);
}
