// maneuver_training.hpp: a CI-size training run on a fixed seed reaches its accuracy, the
// Eigen forward pass equals libtorch's, and training is bit-for-bit reproducible.
#include "harc/walker_arbitration/maneuver_training.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>

#include "test_maps.hpp"

using namespace harc::walker_arbitration;

namespace {

/// Labelled segments from the reference paths of a room with a pillar block: 60 paths.
const std::vector<LabelledSegment>& small_dataset() {
  static const std::vector<LabelledSegment> data = [] {
    const OccupancyMap map = harc::walker_arbitration::test::room(8.0, 8.0, {{3.0, 3.0, 5.0, 5.0}});
    const Roadmap rm = build_roadmap(map);
    PathSetOptions o;
    o.paths = 60;
    o.seed = 11;
    const PathSet set = generate_paths(rm, map, o);
    std::vector<LabelledSegment> segments;
    for (std::size_t k = 0; k < set.paths.size(); ++k)
      for (LabelledSegment& s : curve_segments(set.paths[k].curve, 0.1)) {
        s.path = static_cast<int>(k);
        segments.push_back(s);
      }
    return balance_segments(std::move(segments), 11);
  }();
  return data;
}

}  // namespace

TEST(ManeuverTraining, ACiSizeRunOnAFixedSeedReachesNinetyPercentOnValidation) {
  const auto& data = small_dataset();
  ASSERT_GE(data.size(), 900u);
  TrainOptions o;
  o.seed = 11;
  o.max_epochs = 60;
  o.patience = 10;
  const TrainedNets t = train_maneuver_nets(data, o);
  const ValidationReport& r = t.report;
  EXPECT_EQ(r.train_count + r.validation_count, data.size());
  EXPECT_NEAR(static_cast<double>(r.validation_count) / data.size(), 0.2, 0.05);
  EXPECT_GE(r.accuracy, 0.90) << "Left " << r.class_accuracy[0] << " Right " << r.class_accuracy[1]
                              << " Straight " << r.class_accuracy[2];
  int total = 0;
  for (const auto& row : r.confusion) total += row[0] + row[1] + row[2];
  EXPECT_EQ(static_cast<std::size_t>(total), r.validation_count);
  // An autoencoder, not the mean: each channel's RMSE well below the channel's spread.
  for (int c = 0; c < kFeatureChannels; ++c) {
    double sum = 0.0, sum2 = 0.0;
    for (const LabelledSegment& s : data)
      for (int i = 0; i < kSegmentSamples; ++i) {
        const double v = s.features[static_cast<std::size_t>(c * kSegmentSamples + i)];
        sum += v, sum2 += v * v;
      }
    const double n = static_cast<double>(data.size()) * kSegmentSamples;
    const double spread = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    EXPECT_LT(r.net1_rmse[static_cast<std::size_t>(c)], 0.5 * spread) << "channel " << c;
  }
  EXPECT_GE(r.net1_epochs, 1);
  EXPECT_LE(r.net1_epochs, 60);

  // The controller's Eigen forward pass equals libtorch's on the trained weights.
  const NetManeuverClassifier classifier(t.nets);
  for (std::size_t i = 0; i < 50; ++i) {
    const SegmentFeatures& f = data[i].features;
    const Latent ze = encode(t.nets, f), zt = torch_encode(t.nets, f);
    for (int k = 0; k < kLatentSize; ++k)
      ASSERT_NEAR(ze[k], zt[k], 1e-5 * std::max(1.0f, std::abs(zt[k]))) << i << " " << k;
    const ManeuverProbabilities pe = classifier.classify(f), pt = torch_classify(t.nets, f);
    for (int c = 0; c < kManeuverCount; ++c) ASSERT_NEAR(pe[c], pt[c], 1e-5) << i << " " << c;
  }
}

TEST(ManeuverTraining, IsBitForBitReproducibleForTheSameSeed) {
  std::vector<LabelledSegment> data(small_dataset().begin(), small_dataset().begin() + 200);
  TrainOptions o;
  o.seed = 5;
  o.max_epochs = 3;
  const std::string a = format_maneuver_nets(train_maneuver_nets(data, o).nets);
  const std::string b = format_maneuver_nets(train_maneuver_nets(data, o).nets);
  EXPECT_EQ(a, b);
  o.seed = 6;
  EXPECT_NE(format_maneuver_nets(train_maneuver_nets(data, o).nets), a);
}

TEST(ManeuverTraining, RejectsBadOptionsAndTooLittleData) {
  TrainOptions o;
  o.validation_fraction = 1.0;
  EXPECT_THROW(train_maneuver_nets(small_dataset(), o), harc::InvalidArgument);
  EXPECT_THROW(train_maneuver_nets({}, TrainOptions{}), harc::InvalidArgument);
}
