// semantic_prior_train: trains the FCN baseline (semapp), the ViT autoencoder (semapp2) or
// MAE-semapp2 (masked pre-training on every map, then fine-tuning on the priors) on a data set
// folder (dataset.hpp: index.yaml, scene folders, unlabelled maps) and writes OUT/model.pt.
//
//   semantic_prior_train --data DIR --model fcn|vit|mae --out DIR [--epochs N] [--seed S]
//       [--crop 64] [--patch 8] [--mask-ratio R] [--classes 13|9] [--resume] [see --help]
//
// Split: the scenes of layout --holdout are left out (the test set of a leave-one-layout-out
// fold); the validation set (early stopping) is the next layout in sorted order; the rest
// train. OUT holds model.pt (the best epoch), checkpoint.pt / pretrain_checkpoint.pt (written
// after every epoch; --resume continues from them exactly) and train_log.csv. Exit status 2
// for a bad command line, data set or model option, 1 for anything else.
#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/introspection/cli_args.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "harc/semantic_prior/classes.hpp"
#include "harc/semantic_prior/dataset.hpp"
#include "harc/semantic_prior/evaluation.hpp"
#include "harc/semantic_prior/train.hpp"

namespace sp = harc::semantic_prior;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: semantic_prior_train --data DIR --model fcn|vit|mae --out DIR [options]\n"
    "  --epochs N           prior-training epochs (default 40; early stopping may end sooner)\n"
    "  --pretrain-epochs N  MAE pre-training epochs (default = --epochs)\n"
    "  --seed S             initial weights, batch order, augmentation, masks (default 1)\n"
    "  --crop 64 --patch 8  crop and patch side, px\n"
    "  --mask-ratio R       MAE pre-training mask ratio, 0..0.75 (default 0.75)\n"
    "  --classes 13|9       9: the map folded to semapp's classes (default 13)\n"
    "  --dim 96 --depth 4 --heads 4 --decoder-depth 1   ViT size\n"
    "  --fcn-growth 20 --fcn-stem 32                    FCN size\n"
    "  --lr X (1e-3) --batch B (32) --warmup E (4) --patience P (15) --weight-decay W (0.3)\n"
    "  --stride S           px between training crops (default crop / 2)\n"
    "  --holdout LAYOUT     leave this layout's scenes out (test set)\n"
    "  --threads T          libtorch intra-op threads (default 1)\n"
    "  --resume             continue from OUT's checkpoints\n";

struct Data {
  std::vector<sp::LabelledScene> train, val;
  std::vector<sp::SemanticMap> unlabelled;
  std::vector<std::string> train_names, val_names;
};

sp::SemanticMap folded(sp::SemanticMap m, int classes) {
  if (classes == sp::kNumBaselineClasses) m.cells = sp::to_nine_classes(m.cells);
  return m;
}

Data load(const std::string& dir, const std::string& holdout, int classes) {
  const fs::path root(dir);
  const sp::DatasetIndex index = sp::read_dataset_index((root / "index.yaml").string());
  if (index.scenes.empty()) throw harc::ConfigError((root / "index.yaml").string() + ": no scenes");
  std::vector<std::string> groups;
  for (const auto& s : index.scenes) groups.push_back(s.layout);
  std::set<std::string> layouts(groups.begin(), groups.end());
  if (!holdout.empty() && !layouts.count(holdout))
    throw harc::UsageError("--holdout " + holdout + ": no scene of that layout in " + dir);
  if (layouts.size() < 2 || (!holdout.empty() && layouts.size() < 3))
    throw harc::ConfigError(dir + ": need scenes of at least " + (holdout.empty() ? "2" : "3") +
                            " layouts (train, validation" + (holdout.empty() ? "" : ", test") +
                            ")");
  // The validation layout: the one after the held-out one (or the last) in sorted order.
  std::vector<std::string> sorted(layouts.begin(), layouts.end());
  std::string val_layout = sorted.back();
  if (!holdout.empty()) {
    const auto it = std::find(sorted.begin(), sorted.end(), holdout);
    val_layout = (it + 1 == sorted.end()) ? sorted.front() : *(it + 1);
  }
  Data d;
  for (const auto& s : index.scenes) {
    if (s.layout == holdout) continue;
    const fs::path sd = root / s.dir;
    sp::LabelledScene ls{folded(sp::read_semantic_map((sd / "map.yaml").string()), classes),
                         sp::read_scene_priors(sd.string())};
    if (s.layout == val_layout) {
      d.val.push_back(std::move(ls));
      d.val_names.push_back(s.name);
    } else {
      d.train.push_back(std::move(ls));
      d.train_names.push_back(s.name);
    }
  }
  // Pre-training sees the training maps and the unlabelled ones, never the validation maps.
  for (const auto& s : d.train) d.unlabelled.push_back(s.map);
  for (const auto& u : index.unlabelled)
    d.unlabelled.push_back(folded(sp::read_semantic_map((root / u).string()), classes));
  return d;
}

std::string clock_text(double s) {
  char b[32];
  const int t = static_cast<int>(s + 0.5);
  std::snprintf(b, sizeof b, "%d:%02d:%02d", t / 3600, t / 60 % 60, t % 60);
  return b;
}

// One stage: fit with progress, ETA and checkpoints; resumes from `ckpt` when asked.
void run_stage(sp::Trainer& t, const std::string& name, const std::string& ckpt, bool resume,
               std::ofstream& log) {
  if (resume && fs::exists(ckpt)) {
    t.load_checkpoint(ckpt);
    std::cout << name << ": resumed from " << ckpt << " at step " << t.steps_done() << ", epoch "
              << t.epochs_done() << "\n";
  }
  std::cout << name << ": " << t.steps_per_epoch() << " steps per epoch" << std::endl;
  t.fit(
      [&](const sp::EpochReport& r) {
        std::cout << name << " epoch " << r.epoch << ": train " << r.train_loss << ", val "
                  << r.val_loss << (r.improved ? " *" : "") << std::endl;
        log << name << "," << r.epoch << "," << r.train_loss << "," << r.val_loss << "\n"
            << std::flush;
      },
      [&](const sp::Progress& p) {
        std::cout << "  " << name << " epoch " << p.epoch << "/" << p.epochs << " step " << p.step
                  << "/" << p.total_steps << " loss " << p.train_loss << "  elapsed "
                  << clock_text(p.elapsed_s) << "  ETA " << clock_text(p.eta_s) << std::endl;
      },
      ckpt, 50);
  std::cout << name << ": best epoch " << t.best_epoch() << ", validation loss "
            << t.best_val_loss() << std::endl;
}

int run(const harc::introspection::Args& a) {
  if (a.flag("--help") || a.flag("-h")) {
    std::cout << kUsage;
    return 0;
  }
  const auto data = a.value("--data"), kind = a.value("--model"), out = a.value("--out");
  if (!data || !kind || !out) throw harc::UsageError("--data, --model and --out are required");
  sp::ModelConfig mc;
  mc.kind = sp::parse_model_kind(*kind);
  mc.classes = static_cast<int>(a.integer("--classes", 13, 9, 13));
  mc.crop = static_cast<int>(a.integer("--crop", mc.crop, 8, 256));
  mc.patch = static_cast<int>(a.integer("--patch", mc.patch, 1, 64));
  mc.dim = static_cast<int>(a.integer("--dim", mc.dim, 8, 1024));
  mc.depth = static_cast<int>(a.integer("--depth", mc.depth, 1, 24));
  mc.heads = static_cast<int>(a.integer("--heads", mc.heads, 1, 64));
  mc.decoder_depth = static_cast<int>(a.integer("--decoder-depth", mc.decoder_depth, 0, 8));
  mc.mask_ratio = a.number("--mask-ratio", mc.mask_ratio, 0.0, 0.75);
  mc.fcn_growth = static_cast<int>(a.integer("--fcn-growth", mc.fcn_growth, 1, 128));
  mc.fcn_stem = static_cast<int>(a.integer("--fcn-stem", mc.fcn_stem, 2, 256));
  sp::TrainConfig tc;
  tc.epochs = static_cast<int>(a.integer("--epochs", 40, 1, 100000));
  tc.seed = static_cast<std::uint64_t>(a.integer("--seed", 1, 0, 1LL << 62));
  tc.lr = a.number("--lr", tc.lr, 1e-7, 0.5);
  tc.batch = static_cast<int>(a.integer("--batch", tc.batch, 1, 4096));
  tc.warmup_epochs = static_cast<int>(a.integer("--warmup", std::min(4, tc.epochs - 1), 0, 100000));
  tc.patience = static_cast<int>(a.integer("--patience", tc.patience, 1, 100000));
  tc.weight_decay = a.number("--weight-decay", tc.weight_decay, 0.0, 10.0);
  tc.threads = static_cast<int>(a.integer("--threads", 1, 1, 256));
  const int stride = static_cast<int>(a.integer("--stride", mc.crop / 2, 1, mc.crop));
  const bool resume = a.flag("--resume");

  const auto t0 = std::chrono::steady_clock::now();
  const Data d = load(*data, a.value("--holdout").value_or(""), mc.classes);
  fs::create_directories(*out);
  const fs::path o(*out);
  std::ofstream log(o / "train_log.csv", resume ? std::ios::app : std::ios::trunc);
  if (!resume) log << "stage,epoch,train_loss,val_loss\n";

  sp::PriorModel model(mc, tc.seed);
  std::cout << sp::to_string(mc.kind) << ": " << model.parameter_count() << " parameters; "
            << d.train.size() << " training scenes, " << d.val.size() << " validation scenes ("
            << (d.val_names.empty() ? "" : d.val_names.front()) << "...)" << std::endl;
  if (mc.kind == sp::ModelKind::kMae) {
    const sp::CropBatch pre_train = sp::make_unlabelled_crops(d.unlabelled, mc.crop, stride);
    std::vector<sp::SemanticMap> val_maps;
    for (const auto& s : d.val) val_maps.push_back(s.map);
    const sp::CropBatch pre_val = sp::make_unlabelled_crops(val_maps, mc.crop, mc.crop);
    sp::TrainConfig pc = tc;
    pc.epochs = static_cast<int>(a.integer("--pretrain-epochs", tc.epochs, 1, 100000));
    pc.warmup_epochs = std::min(tc.warmup_epochs, pc.epochs - 1);
    const fs::path done = o / "pretrained.pt";
    if (resume && fs::exists(done)) {
      model = sp::PriorModel::load(done.string());
      std::cout << "pretrain: done before, loaded " << done.string() << std::endl;
    } else {
      std::cout << "pretrain: " << pre_train.n << " crops from " << d.unlabelled.size()
                << " maps, mask ratio " << mc.mask_ratio << std::endl;
      sp::Trainer pre(model, pre_train, pre_val, pc);
      run_stage(pre, "pretrain", (o / "pretrain_checkpoint.pt").string(), resume, log);
      model.save(done.string());
    }
  }
  const sp::TrainingCrops train = sp::make_training_crops(d.train, mc.crop, stride);
  const sp::TrainingCrops val = sp::make_training_crops(d.val, mc.crop, mc.crop);
  std::cout << "priors: " << train.inputs.n << " training crops, " << val.inputs.n
            << " validation crops" << std::endl;
  sp::Trainer trainer(model, train, val, tc);
  run_stage(trainer, "priors", (o / "checkpoint.pt").string(), resume, log);
  model.save((o / "model.pt").string());
  std::cout << "wrote " << (o / "model.pt").string() << " after "
            << clock_text(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
            << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return harc::run_tool("semantic_prior_train", kUsage, [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    const harc::introspection::Args a(
        args, {"--help", "-h", "--resume"},
        {"--data",         "--model",  "--out",     "--epochs",        "--pretrain-epochs",
         "--seed",         "--crop",   "--patch",   "--mask-ratio",    "--classes",
         "--dim",          "--depth",  "--heads",   "--decoder-depth", "--fcn-growth",
         "--fcn-stem",     "--lr",     "--batch",   "--warmup",        "--patience",
         "--weight-decay", "--stride", "--holdout", "--threads"});
    return run(a);
  });
}
