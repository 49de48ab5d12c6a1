#include "harc/semantic_prior/model.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

#include <cmath>
#include <cstring>
#include <mutex>

#include "model_internal.hpp"

namespace harc::semantic_prior {
namespace internal {
namespace {

constexpr double kFormatVersion = 1;
constexpr int kDenseLayers = 4;

// Pre-norm transformer block (ViT): x + MHSA(LN(x)), then x + MLP(LN(x)), MLP ratio 4, GELU.
struct BlockImpl : torch::nn::Module {
  BlockImpl(int dim, int n_heads)
      : heads(n_heads),
        norm1(register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})))),
        qkv(register_module("qkv", torch::nn::Linear(dim, 3 * dim))),
        proj(register_module("proj", torch::nn::Linear(dim, dim))),
        norm2(register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})))),
        fc1(register_module("fc1", torch::nn::Linear(dim, 4 * dim))),
        fc2(register_module("fc2", torch::nn::Linear(4 * dim, dim))) {}
  torch::Tensor forward(torch::Tensor x) {  // B x T x D
    const auto b = x.size(0), t = x.size(1), d = x.size(2);
    const auto qkv_t = qkv(norm1(x)).view({b, t, 3, heads, d / heads}).permute({2, 0, 3, 1, 4});
    const auto q = qkv_t[0], k = qkv_t[1], v = qkv_t[2];  // B x H x T x d
    const double scale = 1.0 / std::sqrt(static_cast<double>(d / heads));
    const auto att = torch::softmax(torch::matmul(q, k.transpose(-2, -1)) * scale, -1);
    x = x + proj(torch::matmul(att, v).transpose(1, 2).reshape({b, t, d}));
    return x + fc2(torch::gelu(fc1(norm2(x))));
  }
  int heads;
  torch::nn::LayerNorm norm1;
  torch::nn::Linear qkv, proj;
  torch::nn::LayerNorm norm2;
  torch::nn::Linear fc1, fc2;
};
TORCH_MODULE(Block);

// semapp2 / MAE-semapp2 (see model.hpp).
struct VitImpl : NetImpl {
  explicit VitImpl(const ModelConfig& cfg)
      : classes(cfg.classes),
        patch(cfg.patch),
        grid(cfg.crop / cfg.patch),
        dim(cfg.dim),
        embed(register_module(
            "embed",
            torch::nn::Conv2d(
                torch::nn::Conv2dOptions(cfg.classes, cfg.dim, cfg.patch).stride(cfg.patch)))),
        enc_norm(register_module("enc_norm",
                                 torch::nn::LayerNorm(torch::nn::LayerNormOptions({cfg.dim})))),
        dec_norm(register_module("dec_norm",
                                 torch::nn::LayerNorm(torch::nn::LayerNormOptions({cfg.dim})))),
        occ_head(register_module("occ_head", torch::nn::Linear(cfg.dim, cfg.patch * cfg.patch))),
        stop_head(register_module("stop_head", torch::nn::Linear(cfg.dim, cfg.patch * cfg.patch))),
        speed_head(
            register_module("speed_head", torch::nn::Linear(cfg.dim, cfg.patch * cfg.patch))),
        recon_head(register_module(
            "recon_head", torch::nn::Linear(cfg.dim, cfg.patch * cfg.patch * cfg.classes))) {
    const std::int64_t tokens = static_cast<std::int64_t>(grid) * grid;
    pos = register_parameter("pos", torch::randn({1, tokens, cfg.dim}) * 0.02);
    dec_pos = register_parameter("dec_pos", torch::randn({1, tokens, cfg.dim}) * 0.02);
    mask_token = register_parameter("mask_token", torch::randn({1, 1, cfg.dim}) * 0.02);
    for (int i = 0; i < cfg.depth; ++i)
      encoder.push_back(register_module("enc" + std::to_string(i), Block(cfg.dim, cfg.heads)));
    for (int i = 0; i < cfg.decoder_depth; ++i)
      decoder.push_back(register_module("dec" + std::to_string(i), Block(cfg.dim, cfg.heads)));
  }

  torch::Tensor tokens(const torch::Tensor& onehot) {
    return embed(onehot).flatten(2).transpose(1, 2) + pos;  // B x T x D
  }
  // The patch embedding of a one-hot patch is a sum of one weight column per pixel: token =
  // bias + sum over the patch's pixels (y, x) of W[:, class(y, x), y, x], a gather-and-sum
  // over a (C p p) x D table: p^2 D adds a token instead of the conv's C p^2 D multiply-adds,
  // and no B x C x S x S one-hot tensor. A plain loop rather than ATen's embedding_bag, which
  // (built without fbgemm) calls a BLAS axpy per table row: 12 % of a whole-map inference
  // (docs/semantic_prior.md). The rows are summed in the same order, so the sums are the same.
  // @pre every label < classes (predict() checks).
  // token[d] += row[d] for d < n, in blocks of 8 that -O2 vectorises (its cost model leaves
  // a loop of unknown length scalar); the same adds as the plain loop.
  static void add_row(float* __restrict token, const float* __restrict row, std::int64_t n) {
    std::int64_t d = 0;
    for (; d + 8 <= n; d += 8)
      for (int k = 0; k < 8; ++k) token[d + k] += row[d + k];
    for (; d < n; ++d) token[d] += row[d];
  }
  torch::Tensor tokens_from_labels(const torch::Tensor& labels) {
    const std::int64_t b = labels.size(0), side = static_cast<std::int64_t>(grid) * patch;
    const std::int64_t pp = static_cast<std::int64_t>(patch) * patch;
    const auto table =
        embed->weight.permute({1, 2, 3, 0}).reshape({classes * pp, dim}).contiguous();
    const auto lab = labels.contiguous();
    auto sums = torch::zeros({b, static_cast<std::int64_t>(grid) * grid, dim});
    const std::uint8_t* in = lab.data_ptr<std::uint8_t>();
    const float* rows = table.data_ptr<float>();
    float* out = sums.data_ptr<float>();
    for (std::int64_t n = 0; n < b; ++n)
      for (std::int64_t gy = 0; gy < grid; ++gy)
        for (std::int64_t gx = 0; gx < grid; ++gx) {
          float* __restrict token = out + ((n * grid + gy) * grid + gx) * dim;
          for (std::int64_t y = 0; y < patch; ++y) {
            const std::uint8_t* px = in + (n * side + gy * patch + y) * side + gx * patch;
            for (std::int64_t x = 0; x < patch; ++x) {
              const float* __restrict row = rows + (px[x] * pp + y * patch + x) * dim;
              add_row(token, row, dim);
            }
          }
        }
    return sums + embed->bias + pos;  // B x T x D
  }
  torch::Tensor encode(torch::Tensor x) {
    for (auto& b : encoder) x = b->forward(x);
    return enc_norm(x);
  }
  torch::Tensor decode(torch::Tensor x) {
    x = x + dec_pos;
    for (auto& b : decoder) x = b->forward(x);
    return dec_norm(x);
  }
  // B x T x (p*p*k), per token a p x p x k patch -> B x k x S x S.
  torch::Tensor unpatchify(const torch::Tensor& t, std::int64_t k) const {
    const auto b = t.size(0);
    return t.reshape({b, grid, grid, patch, patch, k})
        .permute({0, 5, 1, 3, 2, 4})
        .reshape({b, k, grid * patch, grid * patch});
  }

  PriorTensors forward_priors(const torch::Tensor& onehot) override {
    return heads_of(decode(encode(tokens(onehot))));
  }
  PriorTensors predict_priors(const torch::Tensor& labels, int /*classes*/) override {
    return heads_of(decode(encode(tokens_from_labels(labels))));
  }
  PriorTensors heads_of(const torch::Tensor& z) {
    const auto occ_logits = unpatchify(occ_head(z), 1);
    const auto b = occ_logits.size(0);
    return {torch::softmax(occ_logits.reshape({b, -1}), 1).view_as(occ_logits),
            torch::sigmoid(unpatchify(stop_head(z), 1)),
            torch::softplus(unpatchify(speed_head(z), 1))};
  }

  Reconstruction forward_reconstruction(const torch::Tensor& onehot, double mask_ratio) override {
    HARC_THROW_UNLESS(mask_ratio >= 0.0 && mask_ratio < 1.0, mask_ratio);
    const auto tok = tokens(onehot);
    const auto b = tok.size(0), t = tok.size(1);
    const auto keep = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::llround(static_cast<double>(t) * (1.0 - mask_ratio))));
    // Per-sample random permutation of the patches; the first `keep` stay visible.
    const auto shuffle = torch::argsort(torch::rand({b, t}), /*dim=*/1, /*descending=*/false);
    const auto restore = torch::argsort(shuffle, /*dim=*/1, /*descending=*/false);
    const auto visible =
        torch::gather(tok, 1, shuffle.slice(1, 0, keep).unsqueeze(-1).expand({b, keep, dim}));
    auto full = torch::cat({encode(visible), mask_token.expand({b, t - keep, dim})}, 1);
    full = torch::gather(full, 1, restore.unsqueeze(-1).expand({b, t, dim}));
    const auto z = decode(full);
    auto masked = torch::ones({b, t});
    masked.slice(1, 0, keep).zero_();
    masked = torch::gather(masked, 1, restore);
    return {unpatchify(recon_head(z), classes),
            unpatchify(masked.unsqueeze(-1).expand({b, t, patch * patch}), 1)};
  }

  int classes, patch, grid, dim;
  torch::nn::Conv2d embed;
  torch::nn::LayerNorm enc_norm, dec_norm;
  torch::nn::Linear occ_head, stop_head, speed_head, recon_head;
  torch::Tensor pos, dec_pos, mask_token;
  std::vector<Block> encoder, decoder;
};

// BN -> ReLU -> conv, the DenseNet composite function.
torch::nn::Sequential bn_relu_conv(int in, int out, int kernel) {
  return torch::nn::Sequential(
      torch::nn::BatchNorm2d(in), torch::nn::ReLU(),
      torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).padding(kernel / 2).bias(false)));
}

// kDenseLayers layers, each seeing the concatenation of the block input and all earlier outputs.
struct DenseBlockImpl : torch::nn::Module {
  DenseBlockImpl(int in, int growth) : out_channels(in + kDenseLayers * growth) {
    for (int i = 0; i < kDenseLayers; ++i)
      layers.push_back(
          register_module("layer" + std::to_string(i), bn_relu_conv(in + i * growth, growth, 3)));
  }
  torch::Tensor forward(torch::Tensor x) {
    for (auto& l : layers) x = torch::cat({x, l->forward(x)}, 1);
    return x;
  }
  int out_channels;
  std::vector<torch::nn::Sequential> layers;
};
TORCH_MODULE(DenseBlock);

// semapp (see model.hpp): a 4 x 4 stride-4 stem, dense block + transition down (x2),
// bottleneck dense block, transposed-conv up + skip concatenation + 1x1 compression + dense
// block (x2), a 4 x 4 stride-4 transposed conv back to full resolution, one 1x1 head per prior.
// The stem (a patch embedding of 4 px, as the ViT's of 8) and the compressions (DenseNet-BC)
// keep the operations per crop near the ViT's (measured: docs/semantic_prior.md); the same
// parameters at full resolution cost ~30x the ViT's, which this CPU cannot train in budget.
struct FcnImpl : NetImpl {
  explicit FcnImpl(const ModelConfig& cfg) {
    const int g = cfg.fcn_growth;
    stem = register_module(
        "stem",
        torch::nn::Conv2d(
            torch::nn::Conv2dOptions(cfg.classes, cfg.fcn_stem, kStemStride).stride(kStemStride)));
    down1 = register_module("down1", DenseBlock(cfg.fcn_stem, g));  // S/4
    const int c1 = down1->out_channels;
    trans1 = register_module("trans1", bn_relu_conv(c1, c1 / 2, 1));
    down2 = register_module("down2", DenseBlock(c1 / 2, g));  // S/8
    const int c2 = down2->out_channels;
    trans2 = register_module("trans2", bn_relu_conv(c2, c2 / 2, 1));
    bottleneck = register_module("bottleneck", DenseBlock(c2 / 2, g));  // S/16
    const int c3 = bottleneck->out_channels;
    up2 = register_module("up2", torch::nn::ConvTranspose2d(
                                     torch::nn::ConvTranspose2dOptions(c3, c3 / 2, 2).stride(2)));
    const int m2 = c3 / 2 + c2;
    squeeze2 = register_module("squeeze2", bn_relu_conv(m2, m2 / 2, 1));
    dec2 = register_module("dec2", DenseBlock(m2 / 2, g));  // S/8
    const int d2 = dec2->out_channels;
    up1 = register_module("up1", torch::nn::ConvTranspose2d(
                                     torch::nn::ConvTranspose2dOptions(d2, d2 / 2, 2).stride(2)));
    const int m1 = d2 / 2 + c1;
    squeeze1 = register_module("squeeze1", bn_relu_conv(m1, m1 / 2, 1));
    dec1 = register_module("dec1", DenseBlock(m1 / 2, g));  // S/4
    const int d1 = dec1->out_channels;
    out_norm = register_module("out_norm", torch::nn::BatchNorm2d(d1));
    up0 = register_module(
        "up0",
        torch::nn::ConvTranspose2d(
            torch::nn::ConvTranspose2dOptions(d1, kHeadChannels, kStemStride).stride(kStemStride)));
    occ_head = register_module("occ_head", torch::nn::Conv2d(kHeadChannels, 1, 1));
    stop_head = register_module("stop_head", torch::nn::Conv2d(kHeadChannels, 1, 1));
    speed_head = register_module("speed_head", torch::nn::Conv2d(kHeadChannels, 1, 1));
  }
  PriorTensors forward_priors(const torch::Tensor& onehot) override {
    const auto s1 = down1(stem(onehot));                                    // S/4
    const auto s2 = down2(torch::avg_pool2d(trans1->forward(s1), 2));       // S/8
    const auto s3 = bottleneck(torch::avg_pool2d(trans2->forward(s2), 2));  // S/16
    const auto u2 = dec2(squeeze2->forward(torch::cat({up2(s3), s2}, 1)));  // S/8
    const auto u1 = dec1(squeeze1->forward(torch::cat({up1(u2), s1}, 1)));  // S/4
    const auto f = torch::relu(up0(torch::relu(out_norm(u1))));             // S
    const auto occ_logits = occ_head(f);
    const auto b = occ_logits.size(0);
    return {torch::softmax(occ_logits.reshape({b, -1}), 1).view_as(occ_logits),
            torch::sigmoid(stop_head(f)), torch::softplus(speed_head(f))};
  }
  static constexpr int kHeadChannels = 32;
  static constexpr int kStemStride = 4;
  torch::nn::Conv2d stem{nullptr}, occ_head{nullptr}, stop_head{nullptr}, speed_head{nullptr};
  DenseBlock down1{nullptr}, down2{nullptr}, bottleneck{nullptr}, dec2{nullptr}, dec1{nullptr};
  torch::nn::Sequential trans1{nullptr}, trans2{nullptr}, squeeze2{nullptr}, squeeze1{nullptr};
  torch::nn::ConvTranspose2d up2{nullptr}, up1{nullptr}, up0{nullptr};
  torch::nn::BatchNorm2d out_norm{nullptr};
};

std::shared_ptr<NetImpl> make_net(const ModelConfig& cfg) {
  if (cfg.kind == ModelKind::kFcn) return std::make_shared<FcnImpl>(cfg);
  return std::make_shared<VitImpl>(cfg);
}

torch::Tensor meta_of(const ModelConfig& c) {
  return torch::tensor(
      {kFormatVersion, static_cast<double>(c.kind), double(c.classes), double(c.crop),
       double(c.patch), double(c.dim), double(c.depth), double(c.heads), double(c.decoder_depth),
       c.mask_ratio, double(c.fcn_growth), double(c.fcn_stem)},
      torch::kFloat64);
}

}  // namespace

PriorTensors NetImpl::predict_priors(const torch::Tensor& labels, int classes) {
  return forward_priors(one_hot(labels, classes));
}

NetImpl::Reconstruction NetImpl::forward_reconstruction(const torch::Tensor& /*onehot*/,
                                                        double /*mask_ratio*/) {
  throw InvalidArgument("masked reconstruction (MAE pre-training) needs a ViT model");
}

torch::Tensor one_hot(const torch::Tensor& labels, int classes) {
  const int max_label = labels.numel() ? labels.max().item<int>() : 0;
  HARC_THROW_UNLESS(max_label < classes, max_label, classes);
  return torch::one_hot(labels.to(torch::kLong), classes).permute({0, 3, 1, 2}).to(torch::kFloat32);
}

torch::Tensor to_tensor(const CropBatch& crops) {
  HARC_THROW_UNLESS(crops.n >= 1 && crops.crop >= 1, crops.n, crops.crop);
  HARC_THROW_UNLESS(
      crops.labels.size() == static_cast<std::size_t>(crops.n) * crops.crop * crops.crop,
      crops.labels.size(), crops.n, crops.crop);
  auto t = torch::empty({crops.n, crops.crop, crops.crop}, torch::kUInt8);
  std::memcpy(t.data_ptr<std::uint8_t>(), crops.labels.data(), crops.labels.size());
  return t;
}

}  // namespace internal

ModelKind parse_model_kind(const std::string& name) {
  if (name == "fcn") return ModelKind::kFcn;
  if (name == "vit") return ModelKind::kVit;
  if (name == "mae") return ModelKind::kMae;
  throw ConfigError("model kind '" + name + "' is none of fcn, vit, mae");
}

std::string to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::kFcn: return "fcn";
    case ModelKind::kVit: return "vit";
    case ModelKind::kMae: return "mae";
  }
  return "?";
}

void validate(const ModelConfig& c) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw ConfigError("model config: " + what);
  };
  need(c.classes == 13 || c.classes == 9, str("classes = ", c.classes, ", want 13 or 9"));
  need(c.crop >= 8 && c.crop <= 256, str("crop = ", c.crop, ", want 8..256"));
  if (c.kind == ModelKind::kFcn) {
    need(c.crop % 16 == 0,
         str("crop = ", c.crop, " is not a multiple of 16 (a stride-4 stem, two 2x poolings)"));
    need(c.fcn_growth >= 1 && c.fcn_growth <= 128, str("fcn_growth = ", c.fcn_growth));
    need(c.fcn_stem >= 2 && c.fcn_stem <= 256, str("fcn_stem = ", c.fcn_stem));
    return;
  }
  need(c.patch >= 1 && c.crop % c.patch == 0,
       str("patch = ", c.patch, " does not divide crop = ", c.crop));
  need(c.dim >= 8 && c.dim <= 1024, str("dim = ", c.dim, ", want 8..1024"));
  need(c.heads >= 1 && c.dim % c.heads == 0,
       str("heads = ", c.heads, " does not divide dim = ", c.dim));
  need(c.depth >= 1 && c.depth <= 24, str("depth = ", c.depth, ", want 1..24"));
  need(c.decoder_depth >= 0 && c.decoder_depth <= 8,
       str("decoder_depth = ", c.decoder_depth, ", want 0..8"));
  need(c.mask_ratio >= 0.0 && c.mask_ratio <= 0.75,
       str("mask_ratio = ", c.mask_ratio, ", want 0..0.75"));
}

PriorModel::PriorModel(const ModelConfig& cfg, std::uint64_t seed) {
  validate(cfg);
  torch::manual_seed(seed);
  impl_ = std::make_unique<Impl>(cfg, internal::make_net(cfg));
}
PriorModel::PriorModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PriorModel::~PriorModel() = default;
PriorModel::PriorModel(PriorModel&&) noexcept = default;
PriorModel& PriorModel::operator=(PriorModel&&) noexcept = default;

const ModelConfig& PriorModel::config() const { return impl_->cfg; }

std::int64_t PriorModel::parameter_count() const {
  std::int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

void PriorModel::save(const std::string& path) const {
  try {
    torch::serialize::OutputArchive ar;
    impl_->net->save(ar);
    ar.write("meta", internal::meta_of(impl_->cfg));
    ar.save_to(path);
  } catch (const c10::Error& e) {
    throw IoError("cannot write model file " + path + ": " + e.what_without_backtrace());
  }
}

PriorModel PriorModel::load(const std::string& path) {
  torch::serialize::InputArchive ar;
  torch::Tensor meta;
  try {
    ar.load_from(path);
    ar.read("meta", meta);
  } catch (const c10::Error& e) {
    throw ConfigError("model file " + path +
                      " is missing or not a semantic prior model: " + e.what_without_backtrace());
  }
  if (meta.dim() != 1 || meta.size(0) != 12 || meta.scalar_type() != torch::kFloat64)
    throw ConfigError("model file " + path + ": meta tensor of another layout");
  const auto m = meta.accessor<double, 1>();
  if (m[0] != internal::kFormatVersion)
    throw ConfigError(str("model file ", path, ": format version ", m[0], ", this build reads ",
                          internal::kFormatVersion));
  const int kind = static_cast<int>(m[1]);
  if (kind < 0 || kind > 2) throw ConfigError(str("model file ", path, ": model kind ", kind));
  ModelConfig cfg;
  cfg.kind = static_cast<ModelKind>(kind);
  cfg.classes = static_cast<int>(m[2]);
  cfg.crop = static_cast<int>(m[3]);
  cfg.patch = static_cast<int>(m[4]);
  cfg.dim = static_cast<int>(m[5]);
  cfg.depth = static_cast<int>(m[6]);
  cfg.heads = static_cast<int>(m[7]);
  cfg.decoder_depth = static_cast<int>(m[8]);
  cfg.mask_ratio = m[9];
  cfg.fcn_growth = static_cast<int>(m[10]);
  cfg.fcn_stem = static_cast<int>(m[11]);
  try {
    validate(cfg);
  } catch (const ConfigError& e) {
    throw ConfigError("model file " + path + ": " + e.what());
  }
  auto impl = std::make_unique<Impl>(cfg, internal::make_net(cfg));
  try {
    impl->net->load(ar);
  } catch (const c10::Error& e) {
    throw ConfigError("model file " + path +
                      ": weights do not match its architecture: " + e.what_without_backtrace());
  }
  impl->net->eval();
  return PriorModel(std::move(impl));
}

PriorCrops PriorModel::predict(const CropBatch& crops) const {
  HARC_THROW_UNLESS(crops.crop == impl_->cfg.crop, crops.crop, impl_->cfg.crop);
  torch::NoGradGuard no_grad;
  {
    // Concurrent predict() calls (predict_map's workers) read the mode; at most the first
    // after construction or training switches it.
    const std::lock_guard<std::mutex> lock(impl_->mode_mutex);
    if (impl_->net->is_training()) impl_->net->eval();
  }
  const auto labels = internal::to_tensor(crops);
  const int max_label = labels.max().item<int>();
  if (max_label >= impl_->cfg.classes)
    throw InvalidArgument(
        str("crop holds class ", max_label, ", the model has ", impl_->cfg.classes, " classes"));
  const auto out = impl_->net->predict_priors(labels, impl_->cfg.classes);
  PriorCrops p;
  p.n = crops.n;
  p.crop = crops.crop;
  auto copy = [](const torch::Tensor& t, std::vector<float>& v) {
    const auto c = t.contiguous();
    v.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  };
  copy(out.occupancy, p.occupancy);
  copy(out.stop, p.stop);
  copy(out.speed, p.speed);
  return p;
}

Reconstruction PriorModel::reconstruct(const CropBatch& crops, std::uint64_t seed) const {
  HARC_THROW_UNLESS(crops.crop == impl_->cfg.crop, crops.crop, impl_->cfg.crop);
  torch::NoGradGuard no_grad;
  impl_->net->eval();
  torch::manual_seed(seed);
  const auto out = impl_->net->forward_reconstruction(
      internal::one_hot(internal::to_tensor(crops), impl_->cfg.classes), impl_->cfg.mask_ratio);
  Reconstruction r;
  r.n = crops.n;
  r.crop = crops.crop;
  const auto cls = out.logits.argmax(1).to(torch::kUInt8).contiguous();
  const auto msk = out.masked.squeeze(1).to(torch::kUInt8).contiguous();
  r.classes.assign(cls.data_ptr<std::uint8_t>(), cls.data_ptr<std::uint8_t>() + cls.numel());
  r.masked.assign(msk.data_ptr<std::uint8_t>(), msk.data_ptr<std::uint8_t>() + msk.numel());
  return r;
}

}  // namespace harc::semantic_prior
