#include "harc/semantic_prior/train.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>

#include "model_internal.hpp"

namespace harc::semantic_prior {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kValBatch = 64;

// splitmix64: independent, reproducible seeds for (seed, epoch) and (seed, step).
std::uint64_t mix(std::uint64_t seed, std::uint64_t salt, std::uint64_t i) {
  std::uint64_t z = seed ^ (salt * 0x9E3779B97F4A7C15ULL) ^ (i + 0x632BE59BD9B4E019ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

torch::Tensor floats(const std::vector<float>& v, int n, int crop) {
  auto t = torch::empty({n, 1, crop, crop}, torch::kFloat32);
  std::memcpy(t.data_ptr<float>(), v.data(), v.size() * sizeof(float));
  return t;
}

// The same rotation / mirror of a crop's input (S x S) and targets (1 x S x S).
torch::Tensor orient(const torch::Tensor& t, int quarter_turns, bool mirror) {
  const auto d = t.dim();
  auto r = torch::rot90(t, quarter_turns, {d - 2, d - 1});
  return mirror ? r.flip({d - 1}) : r;
}

}  // namespace

TrainingCrops make_training_crops(const std::vector<LabelledScene>& scenes, int crop, int stride) {
  TrainingCrops out;
  out.inputs.crop = out.targets.crop = crop;
  const std::size_t px = static_cast<std::size_t>(crop) * crop;
  std::vector<float> occ(px);
  for (const auto& s : scenes) {
    validate(s.map);
    const std::size_t cells = s.map.cells.size();
    const ScenePriors& p = s.priors;
    for (const FloatGrid* g : {&p.occupancy, &p.stop, &p.speed})
      HARC_THROW_UNLESS(g->height == s.map.height && g->width == s.map.width, g->height, g->width,
                        s.map.height, s.map.width);
    HARC_THROW_UNLESS(p.mask.empty() || p.mask.size() == cells, p.mask.size(), cells);
    HARC_THROW_UNLESS(s.map.height >= crop && s.map.width >= crop, s.map.height, s.map.width, crop);
    const double occ_total = p.occupancy.sum();
    const double min_mass =
        kMinCropOccupancyShare * static_cast<double>(px) / static_cast<double>(cells) * occ_total;
    for (int r0 : crop_origins(s.map.height, crop, stride))
      for (int c0 : crop_origins(s.map.width, crop, stride)) {
        const std::size_t at = out.inputs.labels.size();
        out.inputs.labels.resize(at + px);
        extract_crop(s.map, r0, c0, crop, out.inputs.labels.data() + at);
        double sum = 0.0;
        for (int r = 0; r < crop; ++r)
          for (int c = 0; c < crop; ++c) {
            const std::size_t cell = static_cast<std::size_t>(r0 + r) * s.map.width + c0 + c;
            const std::size_t i = static_cast<std::size_t>(r) * crop + c;
            occ[i] = p.occupancy.values[cell];
            sum += occ[i];
            out.targets.stop.push_back(p.stop.values[cell]);
            out.targets.speed.push_back(p.speed.values[cell]);
            out.mask.push_back(p.mask.empty() ? 1 : p.mask[cell]);
          }
        const bool has = sum > 0.0 && sum >= min_mass;
        for (float v : occ) out.targets.occupancy.push_back(has ? float(v / sum) : 0.0f);
        out.has_occupancy.push_back(has ? 1 : 0);
        ++out.inputs.n;
      }
  }
  out.targets.n = out.inputs.n;
  return out;
}

CropBatch make_unlabelled_crops(const std::vector<SemanticMap>& maps, int crop, int stride) {
  CropBatch out;
  out.crop = crop;
  const std::size_t px = static_cast<std::size_t>(crop) * crop;
  for (const auto& m : maps) {
    validate(m);
    for (int r0 : crop_origins(m.height, crop, stride))
      for (int c0 : crop_origins(m.width, crop, stride)) {
        out.labels.resize(out.labels.size() + px);
        extract_crop(m, r0, c0, crop, out.labels.data() + out.labels.size() - px);
        ++out.n;
      }
  }
  return out;
}

void validate(const TrainConfig& c) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw ConfigError("train config: " + what);
  };
  need(c.epochs >= 1 && c.epochs <= 100000, str("epochs = ", c.epochs));
  need(c.batch >= 1 && c.batch <= 4096, str("batch = ", c.batch));
  need(c.lr > 0 && c.lr < 1, str("lr = ", c.lr));
  need(c.weight_decay >= 0 && c.weight_decay < 10, str("weight_decay = ", c.weight_decay));
  need(c.warmup_epochs >= 0 && c.warmup_epochs < c.epochs,
       str("warmup_epochs = ", c.warmup_epochs, " with epochs = ", c.epochs));
  need(c.patience >= 1, str("patience = ", c.patience));
  need(c.threads >= 1 && c.threads <= 256, str("threads = ", c.threads));
  need(c.weights.occupancy >= 0 && c.weights.stop >= 0 && c.weights.speed >= 0,
       "loss weights must be >= 0");
}

struct Trainer::State {
  State(PriorModel& m, Stage st, const TrainConfig& c, std::int64_t n_train)
      : model(m),
        net(m.impl().net),
        stage(st),
        cfg(c),
        per_epoch((n_train + c.batch - 1) / c.batch),
        optimizer(groups(*net, c), torch::optim::AdamWOptions(c.lr).weight_decay(c.weight_decay)) {}

  static std::vector<torch::optim::OptimizerParamGroup> groups(internal::NetImpl& n,
                                                               const TrainConfig& c) {
    std::vector<torch::Tensor> decay, no_decay;
    for (const auto& p : n.named_parameters()) {
      const bool matrix = p.value().dim() >= 2 && p.key().find("pos") == std::string::npos &&
                          p.key().find("mask_token") == std::string::npos;
      (matrix ? decay : no_decay).push_back(p.value());
    }
    std::vector<torch::optim::OptimizerParamGroup> g;
    g.emplace_back(decay, std::make_unique<torch::optim::AdamWOptions>(
                              torch::optim::AdamWOptions(c.lr).weight_decay(c.weight_decay)));
    g.emplace_back(no_decay, std::make_unique<torch::optim::AdamWOptions>(
                                 torch::optim::AdamWOptions(c.lr).weight_decay(0.0)));
    return g;
  }

  std::vector<torch::Tensor> weights() const {
    std::vector<torch::Tensor> w;
    for (const auto& p : net->parameters()) w.push_back(p.detach().clone());
    for (const auto& b : net->buffers()) w.push_back(b.detach().clone());
    return w;
  }
  void set_weights(const std::vector<torch::Tensor>& w) {
    torch::NoGradGuard ng;
    std::size_t i = 0;
    for (auto& p : net->parameters()) p.copy_(w.at(i++));
    for (auto& b : net->buffers()) b.copy_(w.at(i++));
  }

  // Inputs as uint8 N x S x S, prior targets N x 1 x S x S, has_occ N (float).
  struct Set {
    torch::Tensor labels, occ, stop, speed, mask, has_occ;
    std::int64_t n = 0;
  };
  static Set labels_only(const CropBatch& b) {
    Set s;
    s.labels = internal::to_tensor(b);
    s.n = b.n;
    return s;
  }
  static Set labelled(const TrainingCrops& t) {
    Set s = labels_only(t.inputs);
    HARC_THROW_UNLESS(t.targets.n == t.inputs.n && t.targets.crop == t.inputs.crop &&
                          t.has_occupancy.size() == static_cast<std::size_t>(t.inputs.n),
                      t.targets.n, t.inputs.n, t.targets.crop, t.inputs.crop);
    const std::size_t want = t.inputs.labels.size();
    HARC_THROW_UNLESS(t.targets.occupancy.size() == want && t.targets.stop.size() == want &&
                          t.targets.speed.size() == want,
                      t.targets.occupancy.size(), want);
    s.occ = floats(t.targets.occupancy, t.inputs.n, t.inputs.crop);
    s.stop = floats(t.targets.stop, t.inputs.n, t.inputs.crop);
    s.speed = floats(t.targets.speed, t.inputs.n, t.inputs.crop);
    HARC_THROW_UNLESS(t.mask.size() == want, t.mask.size(), want);
    s.mask = torch::empty({t.inputs.n, 1, t.inputs.crop, t.inputs.crop}, torch::kUInt8);
    std::memcpy(s.mask.data_ptr<std::uint8_t>(), t.mask.data(), want);
    s.mask = s.mask.to(torch::kFloat32);
    s.has_occ = torch::empty({t.inputs.n}, torch::kFloat32);
    for (int i = 0; i < t.inputs.n; ++i) s.has_occ[i] = float(t.has_occupancy[std::size_t(i)]);
    return s;
  }

  // Loss of a batch (rows `idx` of `set`), optionally augmented with `rng`.
  torch::Tensor loss(const Set& set, const torch::Tensor& idx, std::mt19937_64* rng) {
    auto labels = set.labels.index_select(0, idx);
    torch::Tensor occ, stop, speed, mask;
    if (stage == Stage::kPriors) {
      occ = set.occ.index_select(0, idx);
      stop = set.stop.index_select(0, idx);
      speed = set.speed.index_select(0, idx);
      mask = set.mask.index_select(0, idx);
    }
    if (rng) {
      std::vector<torch::Tensor> l, o, st, sp, mk;
      for (std::int64_t i = 0; i < labels.size(0); ++i) {
        const int k = static_cast<int>((*rng)() % 4);
        const bool m = ((*rng)() & 1) != 0;
        l.push_back(orient(labels[i], k, m));
        if (stage == Stage::kPriors) {
          o.push_back(orient(occ[i], k, m));
          st.push_back(orient(stop[i], k, m));
          sp.push_back(orient(speed[i], k, m));
          mk.push_back(orient(mask[i], k, m));
        }
      }
      labels = torch::stack(l);
      if (stage == Stage::kPriors) {
        occ = torch::stack(o);
        stop = torch::stack(st);
        speed = torch::stack(sp);
        mask = torch::stack(mk);
      }
    }
    const auto onehot = internal::one_hot(labels, model.config().classes);
    if (stage == Stage::kPretrain) {
      const auto rec = net->forward_reconstruction(onehot, model.config().mask_ratio);
      const auto ce = torch::nn::functional::cross_entropy(
          rec.logits, labels.to(torch::kLong),
          torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kNone));
      const auto masked = rec.masked.squeeze(1);
      return (ce * masked).sum() / masked.sum().clamp_min(1.0);
    }
    const auto pred = net->forward_priors(onehot);
    const double pixels = static_cast<double>(labels.size(1) * labels.size(2));
    const auto has = set.has_occ.index_select(0, idx);
    const auto occ_per_crop = (pred.occupancy * pixels - occ * pixels).pow(2).mean({1, 2, 3});
    const auto occ_term = (occ_per_crop * has).sum() / has.sum().clamp_min(1.0);
    return cfg.weights.occupancy * occ_term + cfg.weights.stop * torch::mse_loss(pred.stop, stop) +
           cfg.weights.speed * torch::mse_loss(pred.speed, speed);
  }

  double validation_loss() {
    torch::NoGradGuard ng;
    net->eval();
    // Fixed masks for pre-training validation; the training steps reseed before each step.
    torch::manual_seed(mix(cfg.seed, 4, 0));
    double sum = 0.0;
    for (std::int64_t b = 0; b < val.n; b += kValBatch) {
      const std::int64_t e = std::min<std::int64_t>(val.n, b + kValBatch);
      const auto idx = torch::arange(b, e, torch::kInt64);
      sum += loss(val, idx, nullptr).item<double>() * static_cast<double>(e - b);
    }
    return sum / static_cast<double>(val.n);
  }

  // After an epoch's last step: its report, validation and the early-stopping bookkeeping.
  EpochReport close_epoch() {
    EpochReport r;
    r.epoch = ++epochs_done;
    r.train_loss = epoch_loss_sum / static_cast<double>(std::max<std::int64_t>(1, epoch_loss_n));
    epoch_loss_sum = 0.0;
    epoch_loss_n = 0;
    r.val_loss = validation_loss();
    if (r.val_loss < best_val) {
      best_val = r.val_loss;
      best_epoch = r.epoch;
      bad_epochs = 0;
      best = weights();
      r.improved = true;
    } else {
      ++bad_epochs;
    }
    return r;
  }

  std::vector<std::int64_t> epoch_order(std::int64_t epoch) const {
    std::vector<std::int64_t> o(static_cast<std::size_t>(train.n));
    std::iota(o.begin(), o.end(), 0);
    std::mt19937_64 rng(mix(cfg.seed, 1, static_cast<std::uint64_t>(epoch)));
    std::shuffle(o.begin(), o.end(), rng);
    return o;
  }

  PriorModel& model;
  std::shared_ptr<internal::NetImpl> net;
  Stage stage;
  TrainConfig cfg;
  Set train, val;
  std::int64_t per_epoch;
  torch::optim::AdamW optimizer;
  // Counters (all in the checkpoint).
  std::int64_t steps = 0;
  int epochs_done = 0;
  int best_epoch = 0;
  int bad_epochs = 0;
  double best_val = std::numeric_limits<double>::infinity();
  double epoch_loss_sum = 0.0;
  std::int64_t epoch_loss_n = 0;
  std::vector<torch::Tensor> best;
  // Epoch order cache.
  std::int64_t order_epoch = -1;
  std::vector<std::int64_t> order;
};

namespace {
void check_crop(const PriorModel& m, int crop, int n) {
  if (n < 1) throw ConfigError("training: an empty crop set");
  if (crop != m.config().crop)
    throw ConfigError(str("training: crops of ", crop, " px for a model of ", m.config().crop));
}
}  // namespace

Trainer::Trainer(PriorModel& model, const TrainingCrops& train, const TrainingCrops& val,
                 const TrainConfig& cfg) {
  validate(cfg);
  check_crop(model, train.inputs.crop, train.inputs.n);
  check_crop(model, val.inputs.crop, val.inputs.n);
  torch::set_num_threads(cfg.threads);
  s_ = std::make_unique<State>(model, Stage::kPriors, cfg, train.inputs.n);
  s_->train = State::labelled(train);
  s_->val = State::labelled(val);
}

Trainer::Trainer(PriorModel& model, const CropBatch& train, const CropBatch& val,
                 const TrainConfig& cfg) {
  validate(cfg);
  if (model.config().kind == ModelKind::kFcn)
    throw ConfigError("MAE pre-training needs a ViT model (vit or mae), not fcn");
  check_crop(model, train.crop, train.n);
  check_crop(model, val.crop, val.n);
  torch::set_num_threads(cfg.threads);
  s_ = std::make_unique<State>(model, Stage::kPretrain, cfg, train.n);
  s_->train = State::labels_only(train);
  s_->val = State::labels_only(val);
}

Trainer::~Trainer() = default;

double Trainer::learning_rate(std::int64_t step) const {
  const double warm = static_cast<double>(s_->cfg.warmup_epochs * s_->per_epoch);
  const double total = static_cast<double>(s_->cfg.epochs * s_->per_epoch);
  const double t = static_cast<double>(step);
  if (t < warm) return s_->cfg.lr * (t + 1.0) / warm;
  return s_->cfg.lr * 0.5 * (1.0 + std::cos(kPi * std::min(1.0, (t - warm) / (total - warm))));
}

double Trainer::step() {
  State& s = *s_;
  const std::int64_t epoch = s.steps / s.per_epoch;
  const std::int64_t in_epoch = s.steps % s.per_epoch;
  if (s.order_epoch != epoch) {
    s.order = s.epoch_order(epoch);
    s.order_epoch = epoch;
  }
  const std::int64_t b = in_epoch * s.cfg.batch;
  const std::int64_t e = std::min<std::int64_t>(s.train.n, b + s.cfg.batch);
  auto idx = torch::from_blob(s.order.data() + b, {e - b}, torch::kInt64).clone();
  const double lr = learning_rate(s.steps);
  for (auto& g : s.optimizer.param_groups())
    static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
  torch::manual_seed(mix(s.cfg.seed, 2, static_cast<std::uint64_t>(s.steps)));
  std::mt19937_64 rng(mix(s.cfg.seed, 3, static_cast<std::uint64_t>(s.steps)));
  s.net->train();
  const auto loss = s.loss(s.train, idx, s.cfg.augment ? &rng : nullptr);
  s.optimizer.zero_grad();
  loss.backward();
  s.optimizer.step();
  ++s.steps;
  const double v = loss.item<double>();
  s.epoch_loss_sum += v;
  ++s.epoch_loss_n;
  return v;
}

double Trainer::validation_loss() { return s_->validation_loss(); }

EpochReport Trainer::run_epoch() {
  do {
    step();
  } while (s_->steps % s_->per_epoch != 0);
  return s_->close_epoch();
}

bool Trainer::finished() const {
  return s_->epochs_done >= s_->cfg.epochs || s_->bad_epochs >= s_->cfg.patience;
}

void Trainer::restore_best() {
  if (!s_->best.empty()) s_->set_weights(s_->best);
}

std::vector<EpochReport> Trainer::fit(const std::function<void(const EpochReport&)>& on_epoch,
                                      const std::function<void(const Progress&)>& on_progress,
                                      const std::string& checkpoint, int progress_every) {
  State& s = *s_;
  std::vector<EpochReport> reports;
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t first_step = s.steps;
  const std::int64_t total = static_cast<std::int64_t>(s.cfg.epochs) * s.per_epoch;
  while (!finished()) {
    do {
      const double loss = step();
      if (on_progress && (s.steps % std::max(1, progress_every) == 0 || s.steps == total)) {
        Progress p;
        p.epoch = static_cast<int>((s.steps - 1) / s.per_epoch) + 1;  // the step just taken
        p.epochs = s.cfg.epochs;
        p.step = s.steps;
        p.total_steps = total;
        p.train_loss = loss;
        p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // ETA at the pace of this call's steps, to the epoch bound (early stopping may be sooner).
        p.eta_s = p.elapsed_s / static_cast<double>(s.steps - first_step) *
                  static_cast<double>(total - s.steps);
        on_progress(p);
      }
    } while (s.steps % s.per_epoch != 0);
    const EpochReport r = s.close_epoch();
    reports.push_back(r);
    if (on_epoch) on_epoch(r);
    if (!checkpoint.empty()) save_checkpoint(checkpoint);
  }
  restore_best();
  return reports;
}

std::int64_t Trainer::steps_done() const { return s_->steps; }
std::int64_t Trainer::steps_per_epoch() const { return s_->per_epoch; }
int Trainer::epochs_done() const { return s_->epochs_done; }
int Trainer::best_epoch() const { return s_->best_epoch; }
double Trainer::best_val_loss() const { return s_->best_val; }

void Trainer::save_checkpoint(const std::string& path) const {
  const State& s = *s_;
  try {
    torch::serialize::OutputArchive ar, model_ar, optim_ar, best_ar;
    s.net->save(model_ar);
    s.optimizer.save(optim_ar);
    for (std::size_t i = 0; i < s.best.size(); ++i)
      best_ar.write("w" + std::to_string(i), s.best[i]);
    ar.write("model", model_ar);
    ar.write("optim", optim_ar);
    ar.write("best", best_ar);
    ar.write("counters",
             torch::tensor({static_cast<double>(s.stage), static_cast<double>(s.steps),
                            double(s.epochs_done), double(s.best_epoch), double(s.bad_epochs),
                            s.best_val, s.epoch_loss_sum, static_cast<double>(s.epoch_loss_n),
                            static_cast<double>(s.best.size()), static_cast<double>(s.per_epoch)},
                           torch::kFloat64));
    // Written beside and renamed: an interrupted run never leaves a truncated checkpoint.
    ar.save_to(path + ".tmp");
  } catch (const c10::Error& e) {
    throw IoError("cannot write checkpoint " + path + ": " + e.what_without_backtrace());
  }
  std::error_code ec;
  std::filesystem::rename(path + ".tmp", path, ec);
  if (ec) throw IoError("cannot write checkpoint " + path + ": " + ec.message());
}

void Trainer::load_checkpoint(const std::string& path) {
  State& s = *s_;
  torch::serialize::InputArchive ar, model_ar, optim_ar, best_ar;
  torch::Tensor counters;
  try {
    ar.load_from(path);
    ar.read("counters", counters);
    ar.read("model", model_ar);
    ar.read("optim", optim_ar);
    ar.read("best", best_ar);
  } catch (const c10::Error& e) {
    throw ConfigError("checkpoint " + path +
                      " is missing or unreadable: " + e.what_without_backtrace());
  }
  if (counters.numel() != 10)
    throw ConfigError("checkpoint " + path + ": counters of another layout");
  const auto c = counters.accessor<double, 1>();
  if (static_cast<int>(c[0]) != static_cast<int>(s.stage))
    throw ConfigError("checkpoint " + path + " is from the other training stage");
  if (static_cast<std::int64_t>(c[9]) != s.per_epoch)
    throw ConfigError(str("checkpoint ", path, ": ", c[9], " steps per epoch, this data and batch ",
                          "size give ", s.per_epoch));
  try {
    s.net->load(model_ar);
    s.optimizer.load(optim_ar);
    s.best.clear();
    for (int i = 0; i < static_cast<int>(c[8]); ++i) {
      torch::Tensor w;
      best_ar.read("w" + std::to_string(i), w);
      s.best.push_back(w);
    }
  } catch (const c10::Error& e) {
    throw ConfigError("checkpoint " + path +
                      " does not match this model: " + e.what_without_backtrace());
  }
  s.steps = static_cast<std::int64_t>(c[1]);
  s.epochs_done = static_cast<int>(c[2]);
  s.best_epoch = static_cast<int>(c[3]);
  s.bad_epochs = static_cast<int>(c[4]);
  s.best_val = c[5];
  s.epoch_loss_sum = c[6];
  s.epoch_loss_n = static_cast<std::int64_t>(c[7]);
  s.order_epoch = -1;
}

}  // namespace harc::semantic_prior
