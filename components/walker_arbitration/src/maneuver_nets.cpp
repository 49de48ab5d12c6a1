#include "harc/walker_arbitration/maneuver_nets.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "harc/base/error.hpp"
#include "harc/base/file.hpp"

namespace harc::walker_arbitration {
namespace {

constexpr int kMaxWidth = 16 * kSegmentSamples;  // the widest activation (192)
constexpr std::size_t kMaxNetFileBytes = std::size_t{16} << 20;

Layer make_layer(int in, int out, int kernel) {
  Layer l;
  l.in = in, l.out = out, l.kernel = kernel;
  l.weight.assign(static_cast<std::size_t>(in * out * kernel), 0.0f);
  l.bias.assign(static_cast<std::size_t>(out), 0.0f);
  return l;
}

/// y = W x + b (Linear), optionally ReLU.
void dense(const Layer& l, const float* x, float* y, bool relu) {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> w(l.weight.data(), l.out, l.in);
  const Eigen::Map<const Eigen::VectorXf> b(l.bias.data(), l.out);
  Eigen::Map<Eigen::VectorXf> out(y, l.out);
  out.noalias() = w * Eigen::Map<const Eigen::VectorXf>(x, l.in);
  out += b;
  if (relu) out = out.cwiseMax(0.0f);
}

/// Conv1d, kernel 3, padding 1, over kSegmentSamples positions; x and y are [channel][pos].
void conv(const Layer& l, const float* x, float* y, bool relu) {
  constexpr int n = kSegmentSamples;
  for (int o = 0; o < l.out; ++o) {
    float* yo = y + o * n;
    std::fill(yo, yo + n, l.bias[static_cast<std::size_t>(o)]);
    for (int c = 0; c < l.in; ++c) {
      const float* w = &l.weight[static_cast<std::size_t>((o * l.in + c) * kConvKernel)];
      const float* xc = x + c * n;
      for (int i = 0; i < n; ++i) {
        float acc = w[1] * xc[i];
        if (i > 0) acc += w[0] * xc[i - 1];
        if (i + 1 < n) acc += w[2] * xc[i + 1];
        yo[i] += acc;
      }
    }
    if (relu)
      for (int i = 0; i < n; ++i) yo[i] = std::max(yo[i], 0.0f);
  }
}

/// The layers in file order; M is ManeuverNets or const ManeuverNets.
template <class M>
auto layers(M& m) {
  using L = std::conditional_t<std::is_const_v<M>, const Layer, Layer>;
  return std::array<L*, 13>{&m.encoder_conv[0], &m.encoder_conv[1], &m.encoder_conv[2],
                            &m.encoder_fc[0],   &m.encoder_fc[1],   &m.encoder_fc[2],
                            &m.decoder_fc[0],   &m.decoder_fc[1],   &m.decoder_fc[2],
                            &m.decoder_conv[0], &m.decoder_conv[1], &m.decoder_conv[2],
                            &m.classifier};
}

}  // namespace

const std::array<const char*, 13> kManeuverNetLayers = {
    "enc_conv1", "enc_conv2", "enc_conv3", "enc_fc1",   "enc_fc2",   "enc_fc3", "dec_fc1",
    "dec_fc2",   "dec_fc3",   "dec_conv1", "dec_conv2", "dec_conv3", "net2"};

ManeuverNets ManeuverNets::zeros() {
  ManeuverNets m;
  for (int i = 0; i < 3; ++i) {
    const auto u = static_cast<std::size_t>(i);
    m.encoder_conv[u] = make_layer(kEncoderChannels[u], kEncoderChannels[u + 1], kConvKernel);
    m.encoder_fc[u] = make_layer(kEncoderWidths[u], kEncoderWidths[u + 1], 1);
    m.decoder_fc[u] = make_layer(kEncoderWidths[3 - u], kEncoderWidths[2 - u], 1);
    m.decoder_conv[u] = make_layer(kEncoderChannels[3 - u], kEncoderChannels[2 - u], kConvKernel);
  }
  m.classifier = make_layer(kLatentSize, kManeuverCount, 1);
  return m;
}

Latent encode(const ManeuverNets& nets, const SegmentFeatures& features) {
  std::array<float, kMaxWidth> a{}, b{};
  for (int c = 0; c < kFeatureChannels; ++c)
    for (int i = 0; i < kSegmentSamples; ++i) {
      const auto k = static_cast<std::size_t>(c * kSegmentSamples + i);
      a[k] = (features[k] - nets.feature_mean[static_cast<std::size_t>(c)]) /
             nets.feature_scale[static_cast<std::size_t>(c)];
    }
  conv(nets.encoder_conv[0], a.data(), b.data(), true);
  conv(nets.encoder_conv[1], b.data(), a.data(), true);
  conv(nets.encoder_conv[2], a.data(), b.data(), true);
  dense(nets.encoder_fc[0], b.data(), a.data(), true);
  dense(nets.encoder_fc[1], a.data(), b.data(), true);
  Latent z{};
  dense(nets.encoder_fc[2], b.data(), z.data(), false);
  return z;
}

SegmentFeatures decode(const ManeuverNets& nets, const Latent& latent) {
  std::array<float, kMaxWidth> a{}, b{};
  dense(nets.decoder_fc[0], latent.data(), a.data(), true);
  dense(nets.decoder_fc[1], a.data(), b.data(), true);
  dense(nets.decoder_fc[2], b.data(), a.data(), true);
  conv(nets.decoder_conv[0], a.data(), b.data(), true);
  conv(nets.decoder_conv[1], b.data(), a.data(), true);
  SegmentFeatures x{};
  conv(nets.decoder_conv[2], a.data(), x.data(), false);
  for (int c = 0; c < kFeatureChannels; ++c)
    for (int i = 0; i < kSegmentSamples; ++i) {
      const auto k = static_cast<std::size_t>(c * kSegmentSamples + i);
      x[k] = x[k] * nets.feature_scale[static_cast<std::size_t>(c)] +
             nets.feature_mean[static_cast<std::size_t>(c)];
    }
  return x;
}

ManeuverProbabilities classify_latent(const ManeuverNets& nets, const Latent& latent) {
  std::array<float, kManeuverCount> logits{};
  dense(nets.classifier, latent.data(), logits.data(), false);
  const double top = *std::max_element(logits.begin(), logits.end());
  ManeuverProbabilities p{};
  double sum = 0.0;
  for (int c = 0; c < kManeuverCount; ++c)
    sum += p[static_cast<std::size_t>(c)] = std::exp(logits[static_cast<std::size_t>(c)] - top);
  for (double& v : p) v /= sum;
  return p;
}

std::string format_maneuver_nets(const ManeuverNets& nets) {
  std::string out = "harc-maneuver-nets " + std::to_string(kNetFileVersion) + "\n";
  char buf[32];
  const auto values = [&](const float* v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      std::snprintf(buf, sizeof buf, i ? " %.9g" : "%.9g", static_cast<double>(v[i]));
      out += buf;
    }
    out += "\n";
  };
  out += "tensor feature_mean 5\n";
  values(nets.feature_mean.data(), kFeatureChannels);
  out += "tensor feature_scale 5\n";
  values(nets.feature_scale.data(), kFeatureChannels);
  const auto all = layers(nets);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Layer& l = *all[i];
    out += str("tensor ", kManeuverNetLayers[i], ".weight ", l.out, " ", l.in,
               l.kernel > 1 ? " " + std::to_string(l.kernel) : std::string(), "\n");
    values(l.weight.data(), l.weight.size());
    out += str("tensor ", kManeuverNetLayers[i], ".bias ", l.out, "\n");
    values(l.bias.data(), l.bias.size());
  }
  return out;
}

ManeuverNets parse_maneuver_nets(const std::string& text, const std::string& name) {
  if (text.size() > kMaxNetFileBytes)
    throw ConfigError(str(name, ": larger than ", kMaxNetFileBytes, " bytes"));
  ManeuverNets nets = ManeuverNets::zeros();
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  const auto fail = [&](const std::string& why) {
    throw ConfigError(str(name, ":", line_no, ": ", why));
  };
  const auto next = [&]() {
    if (!std::getline(in, line)) {
      ++line_no;
      fail("unexpected end of file");
    }
    ++line_no;
  };
  next();
  if (line != "harc-maneuver-nets " + std::to_string(kNetFileVersion))
    fail(str("not a maneuver-nets file: the first line must be 'harc-maneuver-nets ",
             kNetFileVersion, "'"));
  const auto tensor = [&](const std::string& want_name, std::vector<int> want_shape, float* dest) {
    next();
    std::istringstream head(line);
    std::string word, got_name;
    head >> word >> got_name;
    std::vector<int> shape;
    for (int d; head >> d;) shape.push_back(d);
    if (word != "tensor" || got_name != want_name || shape != want_shape || !head.eof()) {
      std::string want = "tensor " + want_name;
      for (int d : want_shape) want += " " + std::to_string(d);
      fail("expected '" + want + "'");
    }
    std::size_t count = 1;
    for (int d : want_shape) count *= static_cast<std::size_t>(d);
    next();
    const char* p = line.c_str();
    for (std::size_t i = 0; i < count; ++i) {
      char* end = nullptr;
      errno = 0;
      const float v = std::strtof(p, &end);
      if (end == p || errno != 0 || !std::isfinite(v))
        fail(str(want_name, ": value ", i + 1, " of ", count, " missing or not a finite number"));
      dest[i] = v;
      p = end;
    }
    while (*p == ' ') ++p;
    if (*p) fail(str(want_name, ": more than ", count, " values"));
  };
  tensor("feature_mean", {kFeatureChannels}, nets.feature_mean.data());
  tensor("feature_scale", {kFeatureChannels}, nets.feature_scale.data());
  for (float s : nets.feature_scale)
    if (!(s > 0.0f)) fail("feature_scale: every scale must be positive");
  const auto all = layers(nets);
  for (std::size_t i = 0; i < all.size(); ++i) {
    Layer& l = *all[i];
    std::vector<int> shape{l.out, l.in};
    if (l.kernel > 1) shape.push_back(l.kernel);
    tensor(std::string(kManeuverNetLayers[i]) + ".weight", shape, l.weight.data());
    tensor(std::string(kManeuverNetLayers[i]) + ".bias", {l.out}, l.bias.data());
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty()) fail("trailing content after the last tensor");
  }
  return nets;
}

void write_maneuver_nets(const ManeuverNets& nets, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << format_maneuver_nets(nets);
  out.flush();
  if (!out) throw IoError(str(path, ": cannot write: ", std::strerror(errno)));
}

ManeuverNets read_maneuver_nets(const std::string& path) {
  return parse_maneuver_nets(read_file(path, kMaxNetFileBytes), path);
}

NetManeuverClassifier::NetManeuverClassifier(ManeuverNets nets) : nets_(std::move(nets)) {}

std::unique_ptr<NetManeuverClassifier> NetManeuverClassifier::load(const std::string& path) {
  return std::make_unique<NetManeuverClassifier>(read_maneuver_nets(path));
}

ManeuverProbabilities NetManeuverClassifier::classify(const SegmentFeatures& features) const {
  return classify_latent(nets_, encode(nets_, features));
}

}  // namespace harc::walker_arbitration
