#include "harc/walker_arbitration/maneuver_training.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <random>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {
namespace {

namespace nn = torch::nn;

nn::Conv1d conv(int in, int out) {
  return nn::Conv1d(nn::Conv1dOptions(in, out, kConvKernel).padding(1));
}

/// Net1; parameter names are the file's tensor names (kManeuverNetLayers).
struct AutoencoderImpl : nn::Module {
  nn::Conv1d enc_conv1{nullptr}, enc_conv2{nullptr}, enc_conv3{nullptr};
  nn::Linear enc_fc1{nullptr}, enc_fc2{nullptr}, enc_fc3{nullptr};
  nn::Linear dec_fc1{nullptr}, dec_fc2{nullptr}, dec_fc3{nullptr};
  nn::Conv1d dec_conv1{nullptr}, dec_conv2{nullptr}, dec_conv3{nullptr};

  AutoencoderImpl() {
    const auto& c = kEncoderChannels;
    const auto& w = kEncoderWidths;
    enc_conv1 = register_module("enc_conv1", conv(c[0], c[1]));
    enc_conv2 = register_module("enc_conv2", conv(c[1], c[2]));
    enc_conv3 = register_module("enc_conv3", conv(c[2], c[3]));
    enc_fc1 = register_module("enc_fc1", nn::Linear(w[0], w[1]));
    enc_fc2 = register_module("enc_fc2", nn::Linear(w[1], w[2]));
    enc_fc3 = register_module("enc_fc3", nn::Linear(w[2], w[3]));
    dec_fc1 = register_module("dec_fc1", nn::Linear(w[3], w[2]));
    dec_fc2 = register_module("dec_fc2", nn::Linear(w[2], w[1]));
    dec_fc3 = register_module("dec_fc3", nn::Linear(w[1], w[0]));
    dec_conv1 = register_module("dec_conv1", conv(c[3], c[2]));
    dec_conv2 = register_module("dec_conv2", conv(c[2], c[1]));
    dec_conv3 = register_module("dec_conv3", conv(c[1], c[0]));
  }
  /// x: [B, 60] normalised → z: [B, 5]
  torch::Tensor encode(torch::Tensor x) {
    x = x.view({-1, kFeatureChannels, kSegmentSamples});
    x = torch::relu(enc_conv1(x));
    x = torch::relu(enc_conv2(x));
    x = torch::relu(enc_conv3(x)).flatten(1);
    x = torch::relu(enc_fc1(x));
    x = torch::relu(enc_fc2(x));
    return enc_fc3(x);
  }
  torch::Tensor decode(torch::Tensor z) {
    z = torch::relu(dec_fc1(z));
    z = torch::relu(dec_fc2(z));
    z = torch::relu(dec_fc3(z)).view({-1, kEncoderChannels[3], kSegmentSamples});
    z = torch::relu(dec_conv1(z));
    z = torch::relu(dec_conv2(z));
    return dec_conv3(z).flatten(1);
  }
};
TORCH_MODULE(Autoencoder);

struct ClassifierImpl : nn::Module {
  nn::Linear net2{nullptr};
  ClassifierImpl() { net2 = register_module("net2", nn::Linear(kLatentSize, kManeuverCount)); }
  torch::Tensor forward(torch::Tensor z) { return net2(z); }  // logits
};
TORCH_MODULE(Classifier);

/// Both nets as one module, for the joint fine-tuning (parameters shared with the originals).
struct JointImpl : nn::Module {
  JointImpl(Autoencoder a, Classifier c) {
    register_module("net1", std::move(a));
    register_module("net2", std::move(c));
  }
};
TORCH_MODULE(Joint);

/// Copies between a module's named parameters and the weight arrays.
std::vector<std::pair<std::string, Layer*>> named_layers(ManeuverNets& m) {
  std::vector<Layer*> all = {&m.encoder_conv[0], &m.encoder_conv[1], &m.encoder_conv[2],
                             &m.encoder_fc[0],   &m.encoder_fc[1],   &m.encoder_fc[2],
                             &m.decoder_fc[0],   &m.decoder_fc[1],   &m.decoder_fc[2],
                             &m.decoder_conv[0], &m.decoder_conv[1], &m.decoder_conv[2],
                             &m.classifier};
  std::vector<std::pair<std::string, Layer*>> out;
  for (std::size_t i = 0; i < all.size(); ++i) out.push_back({kManeuverNetLayers[i], all[i]});
  return out;
}

void export_weights(nn::Module& module, ManeuverNets& nets) {
  torch::NoGradGuard no_grad;
  // Held here: find() points into the dictionary, which named_parameters() returns by value.
  const auto params = module.named_parameters();
  for (auto& [name, layer] : named_layers(nets)) {
    for (const bool is_weight : {true, false}) {
      const torch::Tensor* t = params.find(name + (is_weight ? ".weight" : ".bias"));
      if (!t) continue;  // the other module's layer
      const torch::Tensor c = t->contiguous();
      std::vector<float>& dest = is_weight ? layer->weight : layer->bias;
      HARC_ASSERT(static_cast<std::size_t>(c.numel()) == dest.size());
      std::copy(c.data_ptr<float>(), c.data_ptr<float>() + c.numel(), dest.begin());
    }
  }
}

void import_weights(const ManeuverNets& nets, nn::Module& module) {
  torch::NoGradGuard no_grad;
  ManeuverNets copy = nets;
  auto params = module.named_parameters();  // find() points into it: keep it alive
  for (auto& [name, layer] : named_layers(copy))
    for (const bool is_weight : {true, false}) {
      torch::Tensor* t = params.find(name + (is_weight ? ".weight" : ".bias"));
      if (!t) continue;
      std::vector<float>& src = is_weight ? layer->weight : layer->bias;
      t->copy_(torch::from_blob(src.data(), t->sizes(), torch::kFloat32));
    }
}

torch::Tensor normalised(const ManeuverNets& nets, const std::vector<const SegmentFeatures*>& x) {
  torch::Tensor t = torch::empty({static_cast<long>(x.size()), kFeatureCount}, torch::kFloat32);
  float* p = t.data_ptr<float>();
  for (const SegmentFeatures* f : x)
    for (int k = 0; k < kFeatureCount; ++k) {
      const auto c = static_cast<std::size_t>(k / kSegmentSamples);
      *p++ = ((*f)[static_cast<std::size_t>(k)] - nets.feature_mean[c]) / nets.feature_scale[c];
    }
  return t;
}

/// Fisher–Yates from the top bits of a 64-bit generator (std::shuffle is library-specific).
void shuffle(std::vector<long>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(static_cast<double>(rng() >> 11) * 0x1.0p-53 *
                                            static_cast<double>(i));
    std::swap(v[i - 1], v[j]);
  }
}

/// One early-stopped training run: `step_loss(batch indices)` trains, `validation_loss()`
/// measures; the parameters of the best epoch are restored at the end.
template <class StepLoss, class ValidationLoss>
void train_loop(nn::Module& module, const char* tag, std::size_t n_train, const TrainOptions& o,
                std::mt19937_64& rng, StepLoss step_loss, ValidationLoss validation_loss,
                int& epochs, int& best_epoch, double& best_loss) {
  torch::optim::Adam adam(module.parameters(), torch::optim::AdamOptions(o.learning_rate));
  std::vector<torch::Tensor> best;
  for (const auto& p : module.parameters()) best.push_back(p.detach().clone());
  best_loss = std::numeric_limits<double>::infinity();
  std::vector<long> order(n_train);
  for (std::size_t i = 0; i < n_train; ++i) order[i] = static_cast<long>(i);
  const auto t0 = std::chrono::steady_clock::now();
  for (int epoch = 1; epoch <= o.max_epochs; ++epoch) {
    module.train();
    shuffle(order, rng);
    double sum = 0.0;
    std::size_t batches = 0;
    for (std::size_t b = 0; b < n_train; b += static_cast<std::size_t>(o.batch_size)) {
      const std::size_t e = std::min(n_train, b + static_cast<std::size_t>(o.batch_size));
      const torch::Tensor idx =
          torch::from_blob(order.data() + b, {static_cast<long>(e - b)}, torch::kLong);
      adam.zero_grad();
      torch::Tensor loss = step_loss(idx);
      loss.backward();
      adam.step();
      sum += loss.item<double>();
      ++batches;
    }
    module.eval();
    double val;
    {
      torch::NoGradGuard no_grad;
      val = validation_loss();
    }
    epochs = epoch;
    if (val < best_loss) {
      best_loss = val, best_epoch = epoch;
      torch::NoGradGuard no_grad;
      const auto params = module.parameters();
      for (std::size_t i = 0; i < params.size(); ++i) best[i].copy_(params[i]);
    }
    if (o.progress) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const int left = std::min(o.max_epochs - epoch, best_epoch + o.patience - epoch);
      *o.progress << tag << " epoch " << std::setw(3) << epoch << "/" << o.max_epochs << "  train "
                  << std::setprecision(5) << sum / static_cast<double>(batches) << "  val " << val
                  << "  best " << best_loss << " (epoch " << best_epoch << ")  " << std::fixed
                  << std::setprecision(1) << elapsed << " s, ETA ≤ " << elapsed / epoch * left
                  << " s" << std::defaultfloat << "\n"
                  << std::flush;
    }
    if (epoch - best_epoch >= o.patience) break;
  }
  torch::NoGradGuard no_grad;
  const auto params = module.parameters();
  for (std::size_t i = 0; i < params.size(); ++i) params[i].copy_(best[i]);
}

}  // namespace

ValidationReport evaluate_maneuver_nets(const ManeuverNets& nets,
                                        const std::vector<LabelledSegment>& segments) {
  ValidationReport r;
  std::array<double, kFeatureChannels> sq{};
  std::size_t correct = 0;
  for (const LabelledSegment& s : segments) {
    const Latent z = encode(nets, s.features);
    const SegmentFeatures back = decode(nets, z);
    for (int k = 0; k < kFeatureCount; ++k) {
      const double d = back[static_cast<std::size_t>(k)] - s.features[static_cast<std::size_t>(k)];
      sq[static_cast<std::size_t>(k / kSegmentSamples)] += d * d;
    }
    const ManeuverProbabilities p = classify_latent(nets, z);
    const auto predicted =
        static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
    ++r.confusion[static_cast<std::size_t>(s.label)][predicted];
    correct += predicted == static_cast<std::size_t>(s.label);
  }
  const double n = static_cast<double>(std::max<std::size_t>(segments.size(), 1));
  for (int c = 0; c < kFeatureChannels; ++c)
    r.net1_rmse[static_cast<std::size_t>(c)] =
        std::sqrt(sq[static_cast<std::size_t>(c)] / (n * kSegmentSamples));
  double mean = 0.0;
  for (int c = 0; c < kManeuverCount; ++c) {
    const auto& row = r.confusion[static_cast<std::size_t>(c)];
    const int total = row[0] + row[1] + row[2];
    r.class_accuracy[static_cast<std::size_t>(c)] =
        total ? static_cast<double>(row[static_cast<std::size_t>(c)]) / total : 0.0;
    mean += r.class_accuracy[static_cast<std::size_t>(c)];
  }
  r.mean_accuracy = mean / kManeuverCount;
  r.accuracy = static_cast<double>(correct) / n;
  r.validation_count = segments.size();
  return r;
}

TrainedNets train_maneuver_nets(const std::vector<LabelledSegment>& segments,
                                const TrainOptions& o) {
  HARC_THROW_UNLESS(o.max_epochs >= 1 && o.patience >= 1 && o.batch_size >= 1 &&
                        o.learning_rate > 0.0 && o.validation_fraction > 0.0 &&
                        o.validation_fraction < 1.0,
                    o.max_epochs, o.patience, o.batch_size, o.learning_rate, o.validation_fraction);
  HARC_THROW_UNLESS(segments.size() >= 10, segments.size());
  const auto t0 = std::chrono::steady_clock::now();
  torch::manual_seed(o.seed);
  torch::set_num_threads(1);
  std::mt19937_64 rng(o.seed);

  // The 80/20 split, seeded, by path (segments without one are their own group).
  std::map<long, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < segments.size(); ++i)
    groups[segments[i].path >= 0 ? segments[i].path : -1 - static_cast<long>(i)].push_back(i);
  std::vector<long> group_ids;
  for (const auto& g : groups) group_ids.push_back(g.first);
  shuffle(group_ids, rng);
  const auto n_val = static_cast<std::size_t>(
      std::llround(o.validation_fraction * static_cast<double>(segments.size())));
  std::vector<const SegmentFeatures*> train_x, val_x;
  std::vector<long> train_y, val_y;
  std::vector<LabelledSegment> validation;
  for (const long id : group_ids)
    for (const std::size_t i : groups[id]) {
      const LabelledSegment& s = segments[i];
      if (val_x.size() < n_val) {
        val_x.push_back(&s.features), val_y.push_back(static_cast<long>(s.label));
        validation.push_back(s);
      } else {
        train_x.push_back(&s.features), train_y.push_back(static_cast<long>(s.label));
      }
    }
  HARC_THROW_UNLESS(!train_x.empty() && !val_x.empty(), train_x.size(), val_x.size());

  // Per-channel normalisation from the training split.
  TrainedNets out{ManeuverNets::zeros(), {}};
  ManeuverNets& nets = out.nets;
  for (int c = 0; c < kFeatureChannels; ++c) {
    double sum = 0.0, sum2 = 0.0;
    for (const SegmentFeatures* f : train_x)
      for (int i = 0; i < kSegmentSamples; ++i) {
        const double v = (*f)[static_cast<std::size_t>(c * kSegmentSamples + i)];
        sum += v, sum2 += v * v;
      }
    const double n = static_cast<double>(train_x.size()) * kSegmentSamples;
    const double mean = sum / n;
    nets.feature_mean[static_cast<std::size_t>(c)] = static_cast<float>(mean);
    nets.feature_scale[static_cast<std::size_t>(c)] =
        static_cast<float>(std::max(std::sqrt(std::max(sum2 / n - mean * mean, 0.0)), 1e-3));
  }
  const torch::Tensor x_train = normalised(nets, train_x), x_val = normalised(nets, val_x);
  const torch::Tensor y_train = torch::tensor(train_y, torch::kLong);
  const torch::Tensor y_val = torch::tensor(val_y, torch::kLong);

  Autoencoder net1;
  ValidationReport& r = out.report;
  double best = 0.0;
  train_loop(
      *net1, "net1", train_x.size(), o, rng,
      [&](const torch::Tensor& idx) {
        const torch::Tensor x = x_train.index_select(0, idx);
        return torch::mse_loss(net1->decode(net1->encode(x)), x);
      },
      [&] { return torch::mse_loss(net1->decode(net1->encode(x_val)), x_val).item<double>(); },
      r.net1_epochs, r.net1_best_epoch, best);
  r.net1_validation_mse = best;
  export_weights(*net1, nets);

  torch::Tensor z_train, z_val;
  {
    torch::NoGradGuard no_grad;
    z_train = net1->encode(x_train).detach();
    z_val = net1->encode(x_val).detach();
  }
  Classifier net2;
  train_loop(
      *net2, "net2", train_x.size(), o, rng,
      [&](const torch::Tensor& idx) {
        return torch::cross_entropy_loss(net2->forward(z_train.index_select(0, idx)),
                                         y_train.index_select(0, idx));
      },
      [&] { return torch::cross_entropy_loss(net2->forward(z_val), y_val).item<double>(); },
      r.net2_epochs, r.net2_best_epoch, best);
  export_weights(*net2, nets);

  // Joint fine-tuning: the encoder learns to put the turn where the linear Net2 can read it,
  // the reconstruction term keeps Net1 an autoencoder.
  const auto joint_loss = [&](const torch::Tensor& x, const torch::Tensor& y) {
    const torch::Tensor z = net1->encode(x);
    return torch::cross_entropy_loss(net2->forward(z), y) + torch::mse_loss(net1->decode(z), x);
  };
  Joint joint(net1, net2);
  train_loop(
      *joint, "joint", train_x.size(), o, rng,
      [&](const torch::Tensor& idx) {
        return joint_loss(x_train.index_select(0, idx), y_train.index_select(0, idx));
      },
      [&] { return joint_loss(x_val, y_val).item<double>(); }, r.joint_epochs, r.joint_best_epoch,
      best);
  export_weights(*net1, nets);
  export_weights(*net2, nets);

  const ValidationReport eval = evaluate_maneuver_nets(nets, validation);
  r.net1_rmse = eval.net1_rmse;
  r.confusion = eval.confusion;
  r.class_accuracy = eval.class_accuracy;
  r.mean_accuracy = eval.mean_accuracy;
  r.accuracy = eval.accuracy;
  r.train_count = train_x.size();
  r.validation_count = val_x.size();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

Latent torch_encode(const ManeuverNets& nets, const SegmentFeatures& features) {
  Autoencoder net1;
  import_weights(nets, *net1);
  torch::NoGradGuard no_grad;
  const torch::Tensor z = net1->encode(normalised(nets, {&features})).contiguous();
  Latent out{};
  std::copy(z.data_ptr<float>(), z.data_ptr<float>() + kLatentSize, out.begin());
  return out;
}

ManeuverProbabilities torch_classify(const ManeuverNets& nets, const SegmentFeatures& features) {
  Autoencoder net1;
  Classifier net2;
  import_weights(nets, *net1);
  import_weights(nets, *net2);
  torch::NoGradGuard no_grad;
  const torch::Tensor p =
      torch::softmax(net2->forward(net1->encode(normalised(nets, {&features}))), 1)
          .to(torch::kFloat64)
          .contiguous();
  ManeuverProbabilities out{};
  std::copy(p.data_ptr<double>(), p.data_ptr<double>() + kManeuverCount, out.begin());
  return out;
}

}  // namespace harc::walker_arbitration
