#include "harc/skeleton/dct_mlp.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "harc/skeleton/dct.hpp"
#include "harc/skeleton/error.hpp"

namespace harc::skeleton {
namespace {

constexpr int kT = kObserved + kHorizon;  // padded length
constexpr int kF = 3 * kJoints;
constexpr std::int64_t kVersion = 1;

struct BlockImpl : torch::nn::Module {
  BlockImpl()
      : fc(register_module("fc", torch::nn::Linear(kT, kT))),
        norm(register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({kF})))) {
    torch::nn::init::xavier_uniform_(fc->weight, 1e-4);
    torch::nn::init::zeros_(fc->bias);
  }
  torch::Tensor forward(const torch::Tensor& x) {  // x: B × T × F
    return x + norm(fc(x.transpose(1, 2)).transpose(1, 2));
  }
  torch::nn::Linear fc;
  torch::nn::LayerNorm norm;
};
TORCH_MODULE(Block);

struct NetImpl : torch::nn::Module {
  explicit NetImpl(int blocks)
      : fc_in(register_module("fc_in", torch::nn::Linear(kF, kF))),
        fc_out(register_module("fc_out", torch::nn::Linear(kF, kF))) {
    for (int i = 0; i < blocks; ++i)
      body.push_back(register_module("block" + std::to_string(i), Block()));
    Eigen::MatrixXd B = dct_basis(kT, kT);  // kT × kT, columns = basis vectors
    auto d = torch::empty({kT, kT}, torch::kFloat32);
    for (int r = 0; r < kT; ++r)
      for (int c = 0; c < kT; ++c) d[r][c] = static_cast<float>(B(r, c));
    basis = register_buffer("basis", d);
    torch::nn::init::xavier_uniform_(fc_out->weight, 1e-8);
    torch::nn::init::zeros_(fc_out->bias);
  }
  // hist: B × 12 × F (root-relative), returns B × 60 × F
  torch::Tensor forward(const torch::Tensor& hist) {
    const auto last = hist.slice(1, kObserved - 1, kObserved);
    const auto padded = torch::cat({hist, last.expand({hist.size(0), kHorizon, kF})}, 1);
    auto x = torch::matmul(basis.t(), padded);  // DCT over time
    x = fc_in(x);
    for (auto& b : body) x = b(x);
    x = fc_out(x);
    x = torch::matmul(basis, x) + padded;  // inverse DCT + residual
    return x.slice(1, kObserved, kT);
  }
  torch::nn::Linear fc_in, fc_out;
  std::vector<Block> body;
  torch::Tensor basis;
};
TORCH_MODULE(Net);

// Root-relative history and future of window w as float tensors (F = 75, row-major joints).
void fill_window(const Dataset& d, const WindowRef& w, float* hist, float* fut) {
  const Pose* h = d.history(w);
  const Eigen::RowVector3d root = h[kObserved - 1].row(kSpineBase);
  for (int t = 0; t < kObserved; ++t)
    for (int j = 0; j < kJoints; ++j)
      for (int c = 0; c < 3; ++c)
        hist[(t * kJoints + j) * 3 + c] = static_cast<float>(h[t](j, c) - root(c));
  if (!fut) return;
  for (int t = 0; t < kHorizon; ++t)
    for (int j = 0; j < kJoints; ++j)
      for (int c = 0; c < 3; ++c)
        fut[(t * kJoints + j) * 3 + c] = static_cast<float>(h[kObserved + t](j, c) - root(c));
}

std::pair<torch::Tensor, torch::Tensor> batch_of(const Dataset& d, const std::vector<WindowRef>& ws,
                                                 std::size_t b, std::size_t e) {
  const auto n = static_cast<std::int64_t>(e - b);
  auto hist = torch::empty({n, kObserved, kF}, torch::kFloat32);
  auto fut = torch::empty({n, kHorizon, kF}, torch::kFloat32);
  for (std::size_t i = b; i < e; ++i) {
    const auto k = static_cast<std::int64_t>(i - b);
    fill_window(d, ws[i], hist[k].data_ptr<float>(), fut[k].data_ptr<float>());
  }
  return {hist, fut};
}

torch::Tensor mpjpe(const torch::Tensor& pred, const torch::Tensor& truth) {
  const auto diff = (pred - truth).view({pred.size(0), pred.size(1), kJoints, 3});
  return diff.norm(2, 3).mean();
}

std::vector<WindowRef> sample(const Dataset& d, int max_n, std::mt19937_64& rng) {
  std::vector<WindowRef> w = d.windows;
  std::shuffle(w.begin(), w.end(), rng);
  if (static_cast<int>(w.size()) > max_n) w.resize(static_cast<std::size_t>(max_n));
  return w;
}

double evaluate_mm(Net& net, const Dataset& d, const std::vector<WindowRef>& ws) {
  torch::NoGradGuard ng;
  net->eval();
  double sum = 0;
  for (std::size_t b = 0; b < ws.size(); b += 256) {
    const auto e = std::min(ws.size(), b + 256);
    auto [h, f] = batch_of(d, ws, b, e);
    sum += mpjpe(net->forward(h), f).item<double>() * static_cast<double>(e - b);
  }
  return 1000.0 * sum / static_cast<double>(ws.size());
}

}  // namespace

struct DctMlpForecaster::Impl {
  explicit Impl(int n_blocks) : blocks(n_blocks), net(n_blocks) {}
  int blocks;
  Net net;
};

DctMlpForecaster::DctMlpForecaster(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DctMlpForecaster::~DctMlpForecaster() = default;

std::unique_ptr<DctMlpForecaster> DctMlpForecaster::train(const Dataset& train, const Dataset& val,
                                                          const DctMlpConfig& cfg,
                                                          TrainCurve* curve) {
  if (train.windows.empty()) throw SkeletonError("DCT-MLP: empty training set");
  if (val.windows.empty()) throw SkeletonError("DCT-MLP: empty validation set");
  if (cfg.blocks < 1 || cfg.epochs < 1 || cfg.batch < 1 || !(cfg.lr > 0) || cfg.threads < 1)
    throw SkeletonError("DCT-MLP config: blocks, epochs, batch, threads must be >= 1 and lr > 0");
  torch::set_num_threads(cfg.threads);
  torch::manual_seed(cfg.seed);
  std::mt19937_64 rng(cfg.seed);
  auto impl = std::make_unique<Impl>(cfg.blocks);
  Net& net = impl->net;
  torch::optim::Adam opt(net->parameters(),
                         torch::optim::AdamOptions(cfg.lr).weight_decay(cfg.weight_decay));
  const std::vector<WindowRef> val_ws = sample(val, cfg.max_val_windows, rng);
  TrainCurve tc;
  for (const auto& p : net->parameters()) tc.parameters += p.numel();
  double best = std::numeric_limits<double>::infinity();
  std::vector<torch::Tensor> best_state;
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t steps_per_epoch =
      (std::min<std::size_t>(train.windows.size(),
                             static_cast<std::size_t>(cfg.max_train_windows)) +
       static_cast<std::size_t>(cfg.batch) - 1) /
      static_cast<std::size_t>(cfg.batch);
  const double total_steps = static_cast<double>(steps_per_epoch) * cfg.epochs;
  std::size_t step = 0;
  for (int ep = 0; ep < cfg.epochs; ++ep) {
    net->train();
    const std::vector<WindowRef> ws = sample(train, cfg.max_train_windows, rng);
    double sum = 0;
    for (std::size_t b = 0; b < ws.size(); b += static_cast<std::size_t>(cfg.batch), ++step) {
      const double lr =
          cfg.lr *
          (0.01 +
           0.99 * 0.5 * (1 + std::cos(3.14159265358979 * static_cast<double>(step) / total_steps)));
      for (auto& g : opt.param_groups())
        static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
      const auto e = std::min(ws.size(), b + static_cast<std::size_t>(cfg.batch));
      auto [h, f] = batch_of(train, ws, b, e);
      const auto pred = net->forward(h);
      const auto loss_pos = mpjpe(pred, f);
      const auto loss_vel = mpjpe(pred.diff(1, 1), f.diff(1, 1));
      const auto loss = loss_pos + loss_vel;
      opt.zero_grad();
      loss.backward();
      opt.step();
      sum += loss_pos.item<double>() * static_cast<double>(e - b);
    }
    tc.train_mpjpe_mm.push_back(1000.0 * sum / static_cast<double>(ws.size()));
    const double v = evaluate_mm(net, val, val_ws);
    tc.val_mpjpe_mm.push_back(v);
    tc.seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (cfg.on_epoch) cfg.on_epoch(ep + 1, tc.train_mpjpe_mm.back(), v);
    if (v < best) {
      best = v;
      tc.best_epoch = ep + 1;
      best_state.clear();
      for (const auto& p : net->parameters()) best_state.push_back(p.detach().clone());
    }
  }
  {
    torch::NoGradGuard ng;
    auto params = net->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) params[i].copy_(best_state[i]);
  }
  net->eval();
  if (curve) *curve = tc;
  return std::unique_ptr<DctMlpForecaster>(new DctMlpForecaster(std::move(impl)));
}

void DctMlpForecaster::save(const std::string& path) const {
  torch::serialize::OutputArchive ar;
  ar.write("meta",
           torch::tensor({kVersion, static_cast<std::int64_t>(kJoints),
                          static_cast<std::int64_t>(kObserved), static_cast<std::int64_t>(kHorizon),
                          static_cast<std::int64_t>(impl_->blocks)}));
  impl_->net->save(ar);
  try {
    ar.save_to(path);
  } catch (const std::exception& e) {
    throw SkeletonError("cannot write DCT-MLP model '" + path + "': " + e.what());
  }
}

std::unique_ptr<DctMlpForecaster> DctMlpForecaster::load(const std::string& path, int threads) {
  torch::set_num_threads(std::max(1, threads));
  torch::serialize::InputArchive ar;
  try {
    ar.load_from(path);
  } catch (const std::exception& e) {
    throw SkeletonError("cannot read DCT-MLP model '" + path +
                        "' (not a harc DCT-MLP torch archive?)");
  }
  torch::Tensor meta;
  if (!ar.try_read("meta", meta) || meta.numel() != 5)
    throw SkeletonError(path + ": DCT-MLP model without a valid meta record");
  const auto m = meta.to(torch::kInt64);
  const auto v = m[0].item<std::int64_t>();
  if (v != kVersion)
    throw SkeletonError(path + ": DCT-MLP model version " + std::to_string(v) +
                        ", this build reads version 1 (retrain it)");
  if (m[1].item<std::int64_t>() != kJoints || m[2].item<std::int64_t>() != kObserved ||
      m[3].item<std::int64_t>() != kHorizon)
    throw SkeletonError(path + ": DCT-MLP model for another layout (" +
                        std::to_string(m[1].item<std::int64_t>()) + " joints, " +
                        std::to_string(m[2].item<std::int64_t>()) + "+" +
                        std::to_string(m[3].item<std::int64_t>()) +
                        " frames); this build uses 25 joints, 12+60 frames");
  const int blocks = static_cast<int>(m[4].item<std::int64_t>());
  if (blocks < 1 || blocks > 256)
    throw SkeletonError(path + ": DCT-MLP model with implausible block count");
  auto impl = std::make_unique<Impl>(blocks);
  try {
    impl->net->load(ar);
  } catch (const std::exception& e) {
    throw SkeletonError(path + ": DCT-MLP parameters do not match the network: " + e.what());
  }
  impl->net->eval();
  return std::unique_ptr<DctMlpForecaster>(new DctMlpForecaster(std::move(impl)));
}

Forecast DctMlpForecaster::predict(const Pose* history) const {
  torch::NoGradGuard ng;
  auto hist = torch::empty({1, kObserved, kF}, torch::kFloat32);
  float* p = hist.data_ptr<float>();
  const Eigen::RowVector3d root = history[kObserved - 1].row(kSpineBase);
  for (int t = 0; t < kObserved; ++t)
    for (int j = 0; j < kJoints; ++j)
      for (int c = 0; c < 3; ++c)
        p[(t * kJoints + j) * 3 + c] = static_cast<float>(history[t](j, c) - root(c));
  const auto out = impl_->net->forward(hist).contiguous();
  const float* o = out.data_ptr<float>();
  std::vector<Pose> poses(kHorizon);
  for (int t = 0; t < kHorizon; ++t)
    for (int j = 0; j < kJoints; ++j)
      for (int c = 0; c < 3; ++c)
        poses[static_cast<std::size_t>(t)](j, c) = o[(t * kJoints + j) * 3 + c] + root(c);
  Forecast f;
  f.hypotheses.push_back(poses);
  f.mean = std::move(poses);
  f.probabilities = {1.0};
  return f;
}

}  // namespace harc::skeleton
