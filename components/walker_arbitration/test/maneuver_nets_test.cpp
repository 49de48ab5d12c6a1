// maneuver_nets.hpp: shapes, the forward pass against a hand computation, the file.
#include "harc/walker_arbitration/maneuver_nets.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>
#include <random>

using namespace harc::walker_arbitration;

namespace {

ManeuverNets random_nets(unsigned seed) {
  ManeuverNets m = ManeuverNets::zeros();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (auto* group : {&m.encoder_conv, &m.encoder_fc, &m.decoder_fc, &m.decoder_conv})
    for (Layer& l : *group) {
      for (float& w : l.weight) w = u(rng);
      for (float& b : l.bias) b = u(rng);
    }
  for (float& w : m.classifier.weight) w = u(rng);
  for (int c = 0; c < kFeatureChannels; ++c)
    m.feature_mean[c] = 0.1f * c, m.feature_scale[c] = 0.5f + c;
  return m;
}

SegmentFeatures some_features() {
  SegmentFeatures f{};
  for (int k = 0; k < kFeatureCount; ++k) f[static_cast<std::size_t>(k)] = std::sin(0.37f * k);
  return f;
}

std::string parse_error(const std::string& text) {
  try {
    parse_maneuver_nets(text, "nets.txt");
  } catch (const harc::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ManeuverNets, HaveTheDocumentedShapes) {
  const ManeuverNets m = ManeuverNets::zeros();
  EXPECT_EQ(m.encoder_conv[0].weight.size(), 8u * 5 * 3);
  EXPECT_EQ(m.encoder_conv[2].weight.size(), 16u * 16 * 3);
  EXPECT_EQ(m.encoder_fc[0].weight.size(), 32u * 192);
  EXPECT_EQ(m.encoder_fc[2].bias.size(), 5u);
  EXPECT_EQ(m.decoder_fc[2].weight.size(), 192u * 32);
  EXPECT_EQ(m.decoder_conv[2].weight.size(), 5u * 8 * 3);
  EXPECT_EQ(m.classifier.weight.size(), 3u * 5);
}

TEST(ManeuverNets, Net2IsASoftmaxOfALinearLayerOnTheLatent) {
  ManeuverNets m = ManeuverNets::zeros();
  // logits = W z + b with W picking z0, z1, z2 and b = (0, 1, −1).
  m.classifier.weight = {1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0};
  m.classifier.bias = {0, 1, -1};
  const Latent z{0.5f, -0.5f, 2.0f, 9.0f, 9.0f};
  const ManeuverProbabilities p = classify_latent(m, z);
  const double e0 = std::exp(0.5), e1 = std::exp(0.5), e2 = std::exp(1.0), sum = e0 + e1 + e2;
  EXPECT_NEAR(p[0], e0 / sum, 1e-7);
  EXPECT_NEAR(p[1], e1 / sum, 1e-7);
  EXPECT_NEAR(p[2], e2 / sum, 1e-7);
}

TEST(ManeuverNets, TheEncoderNormalisesConvolvesWithZeroPaddingAndIsLinearAtTheEnd) {
  // One path through the encoder by hand: conv1 copies channel 0 (centre tap 1), conv2 and
  // conv3 copy channel 0 with taps (1, 1, 1), fc1 sums the 12 positions of channel 0,
  // fc2 copies it, fc3 scales by −2 (no ReLU on the latent).
  ManeuverNets m = ManeuverNets::zeros();
  m.feature_mean[0] = 1.0f;
  m.feature_scale[0] = 2.0f;
  m.encoder_conv[0].weight[1] = 1.0f;  // out 0, in 0, centre
  for (int k = 0; k < 3; ++k) m.encoder_conv[1].weight[k] = m.encoder_conv[2].weight[k] = 1.0f;
  for (int i = 0; i < kSegmentSamples; ++i) m.encoder_fc[0].weight[i] = 1.0f;
  m.encoder_fc[1].weight[0] = 1.0f;
  m.encoder_fc[2].weight[0] = -2.0f;
  SegmentFeatures f{};
  for (int i = 0; i < kSegmentSamples; ++i) f[i] = 1.0f + 2.0f * i;  // normalised: i
  // After conv1: x_i = i; conv2: x_{i−1} + x_i + x_{i+1} with zero padding; conv3 again.
  std::vector<double> a(12), b(12), c(12);
  for (int i = 0; i < 12; ++i) a[i] = i;
  for (int i = 0; i < 12; ++i) b[i] = (i > 0 ? a[i - 1] : 0) + a[i] + (i < 11 ? a[i + 1] : 0);
  for (int i = 0; i < 12; ++i) c[i] = (i > 0 ? b[i - 1] : 0) + b[i] + (i < 11 ? b[i + 1] : 0);
  double sum = 0.0;
  for (double v : c) sum += v;
  const Latent z = encode(m, f);
  EXPECT_NEAR(z[0], -2.0 * sum, 1e-3);
  for (int k = 1; k < kLatentSize; ++k) EXPECT_EQ(z[k], 0.0f);
}

TEST(ManeuverNets, TheFileRoundTripsBitForBit) {
  const ManeuverNets m = random_nets(3);
  const std::string text = format_maneuver_nets(m);
  const ManeuverNets back = parse_maneuver_nets(text, "nets.txt");
  EXPECT_EQ(format_maneuver_nets(back), text);
  const SegmentFeatures f = some_features();
  EXPECT_EQ(encode(back, f), encode(m, f));
  EXPECT_EQ(decode(back, encode(m, f)), decode(m, encode(m, f)));
  const NetManeuverClassifier classifier(back);
  const ManeuverProbabilities p = classifier.classify(f);
  EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-12);
  EXPECT_EQ(p, classify_latent(m, encode(m, f)));
}

TEST(ManeuverNets, BadFilesAreConfigErrorsWithTheLine) {
  const std::string good = format_maneuver_nets(random_nets(4));
  EXPECT_NE(parse_error("harc-maneuver-nets 9\n").find("nets.txt:1: not a maneuver-nets file"),
            std::string::npos);
  EXPECT_NE(parse_error("harc-maneuver-nets 1\n").find("nets.txt:2: unexpected end of file"),
            std::string::npos);
  // Truncated in the middle of the tensors.
  EXPECT_NE(parse_error(good.substr(0, good.size() / 2)).find("nets.txt:"), std::string::npos);
  std::string shape = good;
  shape.replace(shape.find("tensor enc_conv1.weight 8 5 3"), 29, "tensor enc_conv1.weight 8 5 4");
  EXPECT_NE(parse_error(shape).find("nets.txt:6: expected 'tensor enc_conv1.weight 8 5 3'"),
            std::string::npos);
  std::string nan = good;
  const std::size_t line7 = nan.find("\n", nan.find("tensor enc_conv1.weight")) + 1;
  nan.replace(line7, 0, "nan ");
  EXPECT_NE(parse_error(nan).find("nets.txt:7: enc_conv1.weight: value"), std::string::npos);
  std::string scale = good;
  scale.replace(scale.find("\n", scale.find("tensor feature_scale")) + 1, 0, "0 ");
  EXPECT_NE(parse_error(scale).find("nets.txt:5:"), std::string::npos);
  EXPECT_NE(parse_error(good + "junk\n").find("trailing content"), std::string::npos);
  EXPECT_THROW(read_maneuver_nets("/nonexistent/nets.txt"), harc::Error);
}
