// Training: the losses of the FCN, the ViT and MAE pre-training fall on a tiny scene; the
// schedule; checkpoints resume to the very step the uninterrupted run takes; seeded runs repeat.
#include "harc/semantic_prior/train.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <filesystem>
#include <numeric>

#include "model_test_scene.hpp"

namespace harc::semantic_prior {
namespace {

struct Data {
  TrainingCrops train, val;
};
Data tiny_data(int crop = 16) {
  return {make_training_crops({testing::stripe_scene(32, 48, 1), testing::stripe_scene(32, 48, 2)},
                              crop, 8),
          make_training_crops({testing::stripe_scene(32, 32, 3)}, crop, 8)};
}

TrainConfig quick(int epochs) {
  TrainConfig c;
  c.epochs = epochs;
  c.batch = 8;
  c.lr = 3e-3;
  c.warmup_epochs = 1;
  c.patience = epochs;
  c.seed = 3;
  return c;
}

TEST(TrainingCrops, CutEveryCropWithItsTargetsRenormalised) {
  const auto scene = testing::stripe_scene(32, 48, 1);
  const TrainingCrops t = make_training_crops({scene}, 16, 8);
  ASSERT_EQ(t.inputs.n, 3 * 5);
  ASSERT_EQ(t.targets.n, t.inputs.n);
  for (int i = 0; i < t.inputs.n; ++i) {
    const auto b = t.targets.occupancy.begin() + i * 256;
    const double sum = std::accumulate(b, b + 256, 0.0);
    if (t.has_occupancy[static_cast<std::size_t>(i)]) EXPECT_NEAR(sum, 1.0, 1e-5);
    else EXPECT_EQ(sum, 0.0);
  }
  // Crop 1 is at column 8: its pixel (0,0) is the scene's (0,8).
  EXPECT_EQ(t.inputs.labels[256], scene.map.cells[8]);
  EXPECT_EQ(t.targets.speed[256], scene.priors.speed.values[8]);
  LabelledScene bad = scene;
  bad.priors.stop = FloatGrid(32, 47);
  EXPECT_THROW(make_training_crops({bad}, 16, 8), InvalidArgument);
}

TEST(Trainer, ScheduleWarmsUpThenDecaysToZero) {
  const Data d = tiny_data();
  PriorModel m(testing::tiny_vit(), 1);
  TrainConfig c = quick(10);
  c.warmup_epochs = 2;
  Trainer t(m, d.train, d.val, c);
  const std::int64_t per = t.steps_per_epoch(), warm = 2 * per, total = 10 * per;
  EXPECT_LT(t.learning_rate(0), t.learning_rate(warm / 2));
  EXPECT_NEAR(t.learning_rate(warm - 1), c.lr, 1e-12);
  EXPECT_GT(t.learning_rate(warm), t.learning_rate(warm + per));
  EXPECT_LT(t.learning_rate(total - 1), 0.01 * c.lr);
}

TEST(Trainer, VitAndFcnLossesFallOnATinyScene) {
  const Data d = tiny_data();
  for (const ModelConfig& cfg : {testing::tiny_vit(), testing::tiny_fcn()}) {
    SCOPED_TRACE(to_string(cfg.kind));
    PriorModel m(cfg, 2);
    Trainer t(m, d.train, d.val, quick(12));
    const double before = t.validation_loss();
    const auto reports = t.fit();
    ASSERT_EQ(reports.size(), 12u);
    // On 16 px crops the FCN's stride-4 stem leaves it 4 x 4 features: a coarser fit.
    const double bar = cfg.kind == ModelKind::kFcn ? 0.75 : 0.6;
    EXPECT_LT(t.best_val_loss(), bar * before) << "before " << before;
    EXPECT_LT(reports.back().train_loss, reports.front().train_loss);
    // restore_best() left the best epoch's weights in the model.
    EXPECT_NEAR(t.validation_loss(), t.best_val_loss(), 1e-6 * (1 + t.best_val_loss()));
  }
}

TEST(Trainer, MaePretrainingReconstructionLossFalls) {
  const Data d = tiny_data();
  ModelConfig cfg = testing::tiny_vit(ModelKind::kMae);
  cfg.mask_ratio = 0.5;
  PriorModel m(cfg, 2);
  Trainer t(m, d.train.inputs, d.val.inputs, quick(30));
  const double before = t.validation_loss();
  const auto reports = t.fit();
  // 30 crops are learnt well; one unseen scene's masked stripes only partly (the stripe
  // widths and order are random), so the validation bar is lower.
  EXPECT_LT(reports.back().train_loss, 0.6 * reports.front().train_loss);
  EXPECT_LT(t.best_val_loss(), 0.85 * before) << "before " << before;
  // Pre-training needs the ViT's decoder.
  PriorModel fcn(testing::tiny_fcn(), 2);
  EXPECT_THROW(Trainer(fcn, d.train.inputs, d.val.inputs, quick(2)), ConfigError);
}

TEST(Trainer, ResumedCheckpointTakesTheSameNextStep) {
  const Data d = tiny_data();
  const std::string path =
      (std::filesystem::temp_directory_path() / "harc_semantic_ckpt_test.pt").string();
  for (const ModelConfig& cfg : {testing::tiny_vit(), testing::tiny_fcn()}) {
    SCOPED_TRACE(to_string(cfg.kind));
    PriorModel a(cfg, 4);
    Trainer ta(a, d.train, d.val, quick(4));
    ta.run_epoch();
    ta.step();  // mid-epoch
    ta.save_checkpoint(path);
    const double next_a = ta.step();
    const double after_a = ta.step();

    PriorModel b(cfg, 99);  // other initial weights: the checkpoint must replace them
    Trainer tb(b, d.train, d.val, quick(4));
    tb.load_checkpoint(path);
    EXPECT_EQ(tb.steps_done(), ta.steps_done() - 2);
    EXPECT_EQ(tb.epochs_done(), 1);
    EXPECT_EQ(tb.best_epoch(), 1);
    EXPECT_DOUBLE_EQ(tb.step(), next_a);
    EXPECT_DOUBLE_EQ(tb.step(), after_a);
  }
  // A checkpoint of the other stage is refused.
  PriorModel m(testing::tiny_vit(ModelKind::kMae), 1);
  Trainer pre(m, d.train.inputs, d.val.inputs, quick(2));
  EXPECT_THROW(pre.load_checkpoint(path), ConfigError);
  std::filesystem::remove(path);
  EXPECT_THROW(pre.load_checkpoint(path), ConfigError);
}

TEST(Trainer, SeededRunsRepeatExactly) {
  const Data d = tiny_data();
  std::vector<double> losses[2];
  for (auto& l : losses) {
    PriorModel m(testing::tiny_vit(), 6);
    Trainer t(m, d.train, d.val, quick(3));
    for (int i = 0; i < 5; ++i) l.push_back(t.step());
  }
  EXPECT_EQ(losses[0], losses[1]);
}

TEST(Trainer, RejectsBadConfigsAndMismatchedCrops) {
  const Data d = tiny_data();
  PriorModel m(testing::tiny_vit(), 1);
  TrainConfig c = quick(3);
  c.warmup_epochs = 3;
  EXPECT_THROW(Trainer(m, d.train, d.val, c), ConfigError);
  c = quick(3);
  c.batch = 0;
  EXPECT_THROW(Trainer(m, d.train, d.val, c), ConfigError);
  const Data other = tiny_data(8);
  EXPECT_THROW(Trainer(m, other.train, other.val, quick(3)), ConfigError);
}

}  // namespace
}  // namespace harc::semantic_prior
