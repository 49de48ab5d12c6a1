// Whole-map inference by crop averaging: an identity-like predictor gives the input back,
// every pixel is covered, bad predictors and maps are refused.
#include "harc/semantic_prior/inference.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <atomic>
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
  // Every crop is one class here: sharing would predict one crop (this predictor is not pure).
  const PriorMaps out = predict_map(map, count_crops, InferenceConfig{16, 8, 2, 1, false});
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

// A pure predictor whose answers vary within a crop and with its content, so that a crop
// answered at the wrong origin, or twice, shows.
PriorCrops content_dependent(const CropBatch& b) {
  PriorCrops p;
  p.n = b.n;
  p.crop = b.crop;
  const std::size_t px = static_cast<std::size_t>(b.crop) * b.crop;
  for (std::size_t i = 0; i < b.labels.size(); ++i) {
    const std::size_t first = i - i % px;
    p.stop.push_back(0.01F * static_cast<float>(b.labels[i]) + 0.001F * static_cast<float>(i % px) +
                     0.1F * b.labels[first]);
    p.occupancy.push_back(1.0F + p.stop.back());
    p.speed.push_back(2.0F * p.stop.back());
  }
  return p;
}

// 40 x 72: columns 0..31 grass (3); from column 32 on, 3-column stripes cycling through
// walkway, grass, building, entrance, so a crop reaching past column 31 holds 2+ classes.
SemanticMap half_uniform_map() {
  SemanticMap map;
  map.height = 40;
  map.width = 72;
  const std::uint8_t stripes[] = {0, 3, 5, 6};
  for (int r = 0; r < map.height; ++r)
    for (int c = 0; c < map.width; ++c) map.cells.push_back(c < 32 ? 3 : stripes[(c / 3) % 4]);
  return map;
}

void expect_same_maps(const PriorMaps& got, const PriorMaps& want) {
  ASSERT_EQ(got.occupancy.size(), want.occupancy.size());
  for (std::size_t i = 0; i < want.occupancy.size(); ++i) {
    ASSERT_FLOAT_EQ(got.occupancy.values[i], want.occupancy.values[i]) << "pixel " << i;
    ASSERT_FLOAT_EQ(got.stop.values[i], want.stop.values[i]) << "pixel " << i;
    ASSERT_FLOAT_EQ(got.speed.values[i], want.speed.values[i]) << "pixel " << i;
  }
}

TEST(PredictMap, UniformCropsArePredictedOncePerClass) {
  const SemanticMap map = half_uniform_map();
  int crops = 0;
  const CropPredictor counted = [&crops](const CropBatch& b) {
    crops += b.n;
    return content_dependent(b);
  };
  const InferenceConfig every{16, 8, 5, 1, false};
  const PriorMaps want = predict_map(map, counted, every);
  // Row origins 0, 8, 16, 24; column origins 0, 8, ..., 56: 4 x 8 crops.
  EXPECT_EQ(crops, 32);
  crops = 0;
  InferenceConfig shared = every;
  shared.share_uniform_crops = true;
  const PriorMaps got = predict_map(map, counted, shared);
  // The grass crops (columns 0, 8, 16: 12 crops) are predicted once.
  EXPECT_EQ(crops, 32 - 12 + 1);
  expect_same_maps(got, want);
}

TEST(PredictMap, WorkersGiveTheMapOneThreadGives) {
  const SemanticMap map = half_uniform_map();
  for (bool share : {false, true}) {
    const PriorMaps want = predict_map(map, content_dependent, InferenceConfig{16, 4, 3, 1, share});
    for (int workers : {2, 3, 16}) {
      SCOPED_TRACE(::testing::Message() << workers << " workers, sharing " << share);
      std::atomic<int> crops{0};
      const CropPredictor counted = [&crops](const CropBatch& b) {
        crops += b.n;
        return content_dependent(b);
      };
      expect_same_maps(predict_map(map, counted, InferenceConfig{16, 4, 3, workers, share}), want);
      EXPECT_EQ(crops.load(), share ? 7 * 15 - 5 * 7 + 1 : 7 * 15);
    }
  }
}

TEST(PredictMap, AWorkersFailureIsRethrownAfterAllStopped) {
  const SemanticMap map = testing::stripe_scene(40, 72, 3).map;
  std::atomic<int> calls{0};
  const CropPredictor fails_late = [&calls](const CropBatch& b) {
    if (++calls == 3) throw InvalidArgument("third call");
    return identity(b);
  };
  EXPECT_THROW(predict_map(map, fails_late, InferenceConfig{16, 8, 2, 2, false}), InvalidArgument);
  const int after = calls.load();
  EXPECT_LT(after, 16);  // 32 crops in 16 calls: the workers stopped early
  EXPECT_THROW(predict_map(map, identity, InferenceConfig{16, 8, 2, 0, false}), InvalidArgument);
  EXPECT_THROW(predict_map(map, identity, InferenceConfig{16, 8, 2, kMaxInferenceWorkers + 1}),
               InvalidArgument);
}

TEST(PredictMap, AModelOnTwoWorkersGivesTheOneThreadPriors) {
  const PriorModel m(testing::tiny_vit(), 1);
  const SemanticMap map = half_uniform_map();
  const PriorMaps want = predict_map(map, m, InferenceConfig{0, 8, 4, 1, false});
  const PriorMaps got = predict_map(map, m, InferenceConfig{0, 8, 4, 2, true});
  for (std::size_t i = 0; i < want.occupancy.size(); ++i) {
    ASSERT_NEAR(got.occupancy.values[i], want.occupancy.values[i], 1e-7) << "pixel " << i;
    ASSERT_NEAR(got.stop.values[i], want.stop.values[i], 1e-6) << "pixel " << i;
    ASSERT_NEAR(got.speed.values[i], want.speed.values[i], 1e-6) << "pixel " << i;
  }
}

}  // namespace
}  // namespace harc::semantic_prior
