// The prior networks: output shapes and ranges, parameter budgets, seeded determinism, model
// files and their errors, MAE masking.
#include "harc/semantic_prior/model.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "model_test_scene.hpp"

namespace harc::semantic_prior {
namespace {

CropBatch crops_of(const SemanticMap& map, int crop, int n) {
  CropBatch b;
  b.n = n;
  b.crop = crop;
  b.labels.resize(static_cast<std::size_t>(n) * crop * crop);
  for (int i = 0; i < n; ++i)
    extract_crop(map, i, 2 * i, crop, b.labels.data() + static_cast<std::size_t>(i) * crop * crop);
  return b;
}

void expect_valid_priors(const PriorCrops& p, int n, int crop) {
  const std::size_t px = static_cast<std::size_t>(crop) * crop;
  ASSERT_EQ(p.n, n);
  ASSERT_EQ(p.crop, crop);
  ASSERT_EQ(p.occupancy.size(), n * px);
  ASSERT_EQ(p.stop.size(), n * px);
  ASSERT_EQ(p.speed.size(), n * px);
  for (int i = 0; i < n; ++i) {
    const auto b = p.occupancy.begin() + static_cast<std::ptrdiff_t>(i * px);
    EXPECT_NEAR(std::accumulate(b, b + static_cast<std::ptrdiff_t>(px), 0.0), 1.0, 1e-4);
  }
  for (std::size_t i = 0; i < n * px; ++i) {
    ASSERT_GE(p.occupancy[i], 0.0f);
    ASSERT_GE(p.stop[i], 0.0f);
    ASSERT_LE(p.stop[i], 1.0f);
    ASSERT_GE(p.speed[i], 0.0f);
  }
}

TEST(PriorModel, EveryKindGivesThreePriorsOfTheCropsShape) {
  const auto scene = testing::stripe_scene(24, 40, 3);
  for (const ModelConfig& cfg :
       {testing::tiny_vit(), testing::tiny_vit(ModelKind::kMae), testing::tiny_fcn()}) {
    SCOPED_TRACE(to_string(cfg.kind));
    const PriorModel m(cfg, 1);
    expect_valid_priors(m.predict(crops_of(scene.map, 16, 3)), 3, 16);
  }
}

TEST(PriorModel, DefaultFcnAndVitHaveComparableParameterCounts) {
  ModelConfig vit;  // the defaults: crop 64, patch 8, dim 96, depth 4, 4 heads
  ModelConfig fcn;
  fcn.kind = ModelKind::kFcn;
  const auto nv = PriorModel(vit, 1).parameter_count();
  const auto nf = PriorModel(fcn, 1).parameter_count();
  std::printf("parameters: vit %lld, fcn %lld\n", static_cast<long long>(nv),
              static_cast<long long>(nf));
  EXPECT_GT(nv, 300000);
  EXPECT_LT(nv, 1200000);  // a model file under 5 MB
  EXPECT_GT(static_cast<double>(nf), 0.67 * static_cast<double>(nv));
  EXPECT_LT(static_cast<double>(nf), 1.5 * static_cast<double>(nv));
}

TEST(PriorModel, SameSeedSameNetworkOtherSeedAnother) {
  const auto scene = testing::stripe_scene(24, 40, 3);
  const auto crops = crops_of(scene.map, 16, 2);
  const auto a = PriorModel(testing::tiny_vit(), 7).predict(crops);
  const auto b = PriorModel(testing::tiny_vit(), 7).predict(crops);
  const auto c = PriorModel(testing::tiny_vit(), 8).predict(crops);
  EXPECT_EQ(a.occupancy, b.occupancy);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_NE(a.speed, c.speed);
}

TEST(PriorModel, SavedModelLoadsWithItsArchitectureAndWeights) {
  const auto dir = std::filesystem::temp_directory_path() / "harc_semantic_model_test";
  std::filesystem::create_directories(dir);
  const auto scene = testing::stripe_scene(24, 40, 3);
  const auto crops = crops_of(scene.map, 16, 2);
  for (const ModelConfig& cfg : {testing::tiny_vit(ModelKind::kMae), testing::tiny_fcn()}) {
    SCOPED_TRACE(to_string(cfg.kind));
    const std::string path = (dir / (to_string(cfg.kind) + ".pt")).string();
    const PriorModel m(cfg, 5);
    m.save(path);
    const PriorModel back = PriorModel::load(path);
    EXPECT_EQ(back.config().kind, cfg.kind);
    EXPECT_EQ(back.config().crop, cfg.crop);
    EXPECT_EQ(back.parameter_count(), m.parameter_count());
    EXPECT_EQ(back.predict(crops).stop, m.predict(crops).stop);
  }
  const std::string junk = (dir / "junk.pt").string();
  std::ofstream(junk) << "not a model\n";
  try {
    PriorModel::load(junk);
    FAIL() << "a junk file loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
  }
  EXPECT_THROW(PriorModel::load((dir / "absent.pt").string()), ConfigError);
  std::filesystem::remove_all(dir);
}

TEST(PriorModel, RejectsClassIndicesBeyondItsClassesAndBadConfigs) {
  ModelConfig nine = testing::tiny_vit();
  nine.classes = 9;
  const PriorModel m(nine, 1);
  CropBatch b{1, 16, std::vector<std::uint8_t>(256, 8)};
  EXPECT_NO_THROW(m.predict(b));
  b.labels[17] = 9;  // sitting area: not one of semapp's 9 classes
  EXPECT_THROW(m.predict(b), InvalidArgument);
  CropBatch wrong_size{1, 8, std::vector<std::uint8_t>(64, 0)};
  EXPECT_THROW(m.predict(wrong_size), InvalidArgument);

  ModelConfig bad = testing::tiny_vit();
  bad.patch = 5;
  EXPECT_THROW(PriorModel(bad, 1), ConfigError);
  bad = testing::tiny_vit();
  bad.mask_ratio = 0.8;
  EXPECT_THROW(PriorModel(bad, 1), ConfigError);
  bad = testing::tiny_vit();
  bad.classes = 12;
  EXPECT_THROW(PriorModel(bad, 1), ConfigError);
  EXPECT_THROW(parse_model_kind("cnn"), ConfigError);
  EXPECT_EQ(parse_model_kind("mae"), ModelKind::kMae);
}

TEST(PriorModel, MaskRatioHidesThatShareOfWholePatches) {
  const auto scene = testing::stripe_scene(24, 40, 3);
  const auto crops = crops_of(scene.map, 16, 4);
  for (double ratio : {0.0, 0.25, 0.5, 0.75}) {
    SCOPED_TRACE(ratio);
    ModelConfig cfg = testing::tiny_vit(ModelKind::kMae);
    cfg.mask_ratio = ratio;
    const PriorModel m(cfg, 1);
    const Reconstruction r = m.reconstruct(crops, 11);
    ASSERT_EQ(r.masked.size(), crops.labels.size());
    for (int i = 0; i < crops.n; ++i) {
      int masked_patches = 0;
      for (int pr = 0; pr < 4; ++pr)
        for (int pc = 0; pc < 4; ++pc) {
          // Every pixel of a patch shares its patch's state.
          const std::size_t base = static_cast<std::size_t>(i) * 256;
          const std::uint8_t first =
              r.masked[base + static_cast<std::size_t>(pr * 4 * 16 + pc * 4)];
          for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x)
              ASSERT_EQ(r.masked[base + static_cast<std::size_t>((pr * 4 + y) * 16 + pc * 4 + x)],
                        first);
          masked_patches += first;
        }
      EXPECT_EQ(masked_patches, static_cast<int>(std::lround(16 * ratio)));
    }
    for (std::uint8_t c : r.classes) ASSERT_LT(c, 13);
  }
  EXPECT_THROW(PriorModel(testing::tiny_fcn(), 1).reconstruct(crops_of(scene.map, 16, 1), 1),
               InvalidArgument);
}

}  // namespace
}  // namespace harc::semantic_prior
