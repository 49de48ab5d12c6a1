// Whole-map inference by crop averaging: an identity-like predictor gives the input back,
// every pixel is covered, bad predictors and maps are refused.
#include "harc/semantic_prior/inference.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <numeric>

#include "model_test_scene.hpp"

namespace harc::semantic_prior {
namespace {

// Answers each crop with its own class indices as every prior: the averaged map must be the
// input's classes exactly (and the occupancy those classes normalised).
PriorCrops identity(const CropBatch& b) {
  PriorCrops p;
  p.n = b.n;
  p.crop = b.crop;
  p.occupancy.assign(b.labels.begin(), b.labels.end());
  p.stop = p.occupancy;
  p.speed = p.occupancy;
  return p;
}

TEST(CropOrigins, CoverTheAxisWithTheLastCropFlushWithTheBorder) {
  EXPECT_EQ(crop_origins(64, 64, 32), (std::vector<int>{0}));
  EXPECT_EQ(crop_origins(100, 64, 32), (std::vector<int>{0, 32, 36}));
  EXPECT_EQ(crop_origins(128, 64, 32), (std::vector<int>{0, 32, 64}));
  EXPECT_EQ(crop_origins(20, 64, 16), (std::vector<int>{0}));
  EXPECT_THROW(crop_origins(100, 64, 0), InvalidArgument);
  EXPECT_THROW(crop_origins(100, 64, 65), InvalidArgument);
}

TEST(PredictMap, IdentityPredictorReturnsTheInput) {
  for (int stride : {1, 5, 16}) {
    SCOPED_TRACE(stride);
    for (const auto& [rows, cols] : {std::pair{37, 29}, std::pair{10, 12}, std::pair{16, 48}}) {
      const SemanticMap map = testing::stripe_scene(rows, cols, 9).map;
      const PriorMaps out = predict_map(map, identity, InferenceConfig{16, stride, 7});
      ASSERT_EQ(out.occupancy.height, rows);
      ASSERT_EQ(out.occupancy.width, cols);
      const double sum = std::accumulate(map.cells.begin(), map.cells.end(), 0.0);
      for (std::size_t i = 0; i < map.cells.size(); ++i) {
        ASSERT_FLOAT_EQ(out.stop.values[i], map.cells[i]) << "pixel " << i;
        ASSERT_FLOAT_EQ(out.speed.values[i], map.cells[i]) << "pixel " << i;
        ASSERT_NEAR(out.occupancy.values[i], map.cells[i] / sum, 1e-6) << "pixel " << i;
      }
    }
  }
}

TEST(PredictMap, AveragesOverlappingCrops) {
  // A predictor that answers crop k with the value k everywhere: with crop 16, stride 8 on a
  // 16 x 32 map the crops are at columns 0, 8, 16; column 10 lies in crops 0 and 1.
  int calls = 0;
  const CropPredictor count_crops = [&calls](const CropBatch& b) {
    PriorCrops p{b.n, b.crop, {}, {}, {}};
    for (int i = 0; i < b.n; ++i)
      for (int j = 0; j < b.crop * b.crop; ++j) p.stop.push_back(static_cast<float>(calls + i));
    calls += b.n;
    p.occupancy = p.speed = p.stop;
    return p;
  };
  SemanticMap map;
  map.height = 16;
  map.width = 32;
  map.cells.assign(16 * 32, 0);
  const PriorMaps out = predict_map(map, count_crops, InferenceConfig{16, 8, 2});
  EXPECT_EQ(calls, 3);
  EXPECT_FLOAT_EQ(out.stop.values[3], 0.0f);   // crop 0 only
  EXPECT_FLOAT_EQ(out.stop.values[10], 0.5f);  // crops 0, 1
  EXPECT_FLOAT_EQ(out.stop.values[20], 1.5f);  // crops 1, 2
  EXPECT_FLOAT_EQ(out.stop.values[31], 2.0f);  // crop 2 only
}

TEST(PredictMap, WithAModelGivesNormalisedPriors) {
  const PriorModel m(testing::tiny_vit(), 1);
  const SemanticMap map = testing::stripe_scene(40, 56, 2).map;
  const PriorMaps out = predict_map(map, m, InferenceConfig{0, 8, 16});
  ASSERT_EQ(out.occupancy.size(), map.cells.size());
  EXPECT_NEAR(std::accumulate(out.occupancy.values.begin(), out.occupancy.values.end(), 0.0), 1.0,
              1e-4);
  for (std::size_t i = 0; i < out.stop.size(); ++i) {
    ASSERT_GE(out.stop.values[i], 0.0f);
    ASSERT_LE(out.stop.values[i], 1.0f);
    ASSERT_GE(out.speed.values[i], 0.0f);
  }
}

TEST(PredictMap, RefusesBadMapsAndPredictors) {
  const SemanticMap map = testing::stripe_scene(20, 20, 2).map;
  const CropPredictor short_answer = [](const CropBatch& b) {
    PriorCrops p = identity(b);
    p.stop.pop_back();
    return p;
  };
  EXPECT_THROW(predict_map(map, short_answer, InferenceConfig{16, 8, 4}), InvalidArgument);
  SemanticMap broken = map;
  broken.cells.pop_back();
  EXPECT_THROW(predict_map(broken, identity, InferenceConfig{16, 8, 4}), InvalidArgument);
  EXPECT_THROW(predict_map(map, identity, InferenceConfig{16, 0, 4}), InvalidArgument);
}

}  // namespace
}  // namespace harc::semantic_prior
