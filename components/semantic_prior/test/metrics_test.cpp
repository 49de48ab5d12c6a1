#include "harc/semantic_prior/metrics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>

#include "harc/semantic_prior/evaluation.hpp"

using namespace harc::semantic_prior;
using ::testing::HasSubstr;

namespace {

FloatGrid delta(int h, int w, int row, int col) {
  FloatGrid g(h, w);
  g.at(row, col) = 1.0F;
  return g;
}

}  // namespace

TEST(Metrics, KlOfIdenticalMapsIsZero) {
  FloatGrid p(8, 8);
  for (std::size_t i = 0; i < p.size(); ++i) p.values[i] = static_cast<float>(i % 5);
  EXPECT_NEAR(kl_divergence(p, p), 0.0, 1e-12);
  EXPECT_NEAR(reverse_kl_divergence(p, p), 0.0, 1e-12);
  // Scale does not matter: both are normalised.
  FloatGrid q = p;
  for (float& v : q.values) v *= 7.0F;
  EXPECT_NEAR(kl_divergence(p, q), 0.0, 1e-9);
}

TEST(Metrics, KlMatchesTheFormulaOnTwoCells) {
  FloatGrid p(1, 2), q(1, 2);
  p.values = {0.75F, 0.25F};
  q.values = {0.5F, 0.5F};
  const double e = kKlEpsilon;
  auto hat = [&](double v) { return (v + e) / (1 + 2 * e); };
  const double want =
      hat(0.75) * std::log(hat(0.75) / hat(0.5)) + hat(0.25) * std::log(hat(0.25) / hat(0.5));
  EXPECT_NEAR(kl_divergence(p, q), want, 1e-9);
  EXPECT_NEAR(kl_divergence(p, q), 0.75 * std::log(1.5) + 0.25 * std::log(0.5), 1e-5);
  const double rev =
      hat(0.5) * std::log(hat(0.5) / hat(0.75)) + hat(0.5) * std::log(hat(0.5) / hat(0.25));
  EXPECT_NEAR(reverse_kl_divergence(p, q), rev, 1e-9);
  EXPECT_GT(reverse_kl_divergence(p, q), kl_divergence(p, q));  // asymmetric
}

TEST(Metrics, EpsilonBoundsKlWhereThePredictionIsZero) {
  const FloatGrid p = delta(4, 4, 1, 1);
  const FloatGrid q = delta(4, 4, 2, 2);
  const double kl = kl_divergence(p, q);
  EXPECT_TRUE(std::isfinite(kl));
  EXPECT_NEAR(kl, std::log(1.0 / kKlEpsilon), 0.01);  // ≈ log((1+ε)/ε)
}

TEST(Metrics, MaskRestrictsTheCells) {
  FloatGrid p(1, 3), q(1, 3);
  p.values = {1.0F, 1.0F, 5.0F};
  q.values = {1.0F, 1.0F, 0.0F};
  EXPECT_GT(kl_divergence(p, q), 0.1);
  EXPECT_NEAR(kl_divergence(p, q, {1, 1, 0}), 0.0, 1e-12);
  EXPECT_THROW(kl_divergence(p, q, {1, 1}), harc::InvalidArgument);
  EXPECT_THROW(kl_divergence(p, q, {0, 0, 0}), harc::InvalidArgument);
}

TEST(Metrics, EmdOfAOneCellShiftIsOneCellInMetres) {
  const FloatGrid p = delta(16, 16, 5, 5);
  EXPECT_NEAR(emd_metres(p, delta(16, 16, 5, 6), 0.4), 0.4, 1e-5);
  EXPECT_NEAR(emd_metres(p, delta(16, 16, 6, 5), 0.4), 0.4, 1e-5);
  EXPECT_NEAR(emd_metres(p, delta(16, 16, 8, 9), 0.4), 0.4 * 5.0, 1e-4);  // 3-4-5
  EXPECT_NEAR(emd_metres(p, p, 0.4), 0.0, 1e-6);
}

TEST(Metrics, EmdOnDownsampledSignatures) {
  // 64 × 64 with at most 16 bins a side: blocks of 4 cells; a shift of one block = 4 cells.
  EmdOptions opt;
  opt.max_bins_side = 16;
  const FloatGrid p = delta(64, 64, 10, 10);
  EXPECT_NEAR(emd_metres(p, delta(64, 64, 10, 14), 0.4, {}, opt), 4 * 0.4, 1e-4);
  // Within one block the shift is invisible.
  EXPECT_NEAR(emd_metres(p, delta(64, 64, 10, 11), 0.4, {}, opt), 0.0, 1e-6);
  // Half the mass moved by 2 blocks: EMD = 0.5 · 8 cells.
  FloatGrid q = p;
  q.at(10, 10) = 0.5F;
  q.at(18, 10) = 0.5F;
  EXPECT_NEAR(emd_metres(p, q, 0.4, {}, opt), 0.5 * 8 * 0.4, 1e-4);
  opt.max_bins_side = 0;
  EXPECT_THROW(emd_metres(p, q, 0.4, {}, opt), harc::InvalidArgument);
}

TEST(Metrics, EvaluatePriorRefusesNanAndMismatchedGrids) {
  FloatGrid p(2, 2, 1.0F);
  FloatGrid q(2, 2, 1.0F);
  q.values[1] = std::nanf("");
  EXPECT_THROW(evaluate_prior(p, q, 0.4), harc::InvalidArgument);
  EXPECT_THROW(evaluate_prior(p, FloatGrid(2, 3), 0.4), harc::InvalidArgument);
  const PriorMetrics m = evaluate_prior(p, p, 0.4);
  EXPECT_NEAR(m.kl + m.reverse_kl + m.emd_m, 0.0, 1e-6);
}

TEST(Evaluation, MeanStdAndTheTable) {
  const MeanStd m = mean_std({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(format_mean_std(m), "2.50 ± 1.29");
  EXPECT_DOUBLE_EQ(mean_std({7.0}).std, 0.0);
  EXPECT_THROW(mean_std({}), harc::InvalidArgument);

  ResultsTable t;
  t.add("occupancy", "fcn", "s0", {1.0, 2.0, 10.0});
  t.add("occupancy", "fcn", "s1", {3.0, 4.0, 30.0});
  t.add("occupancy", "semapp2", "s0", {0.5, 1.0, 5.0});
  t.add("occupancy", "semapp2", "s1", {1.5, 3.0, 15.0});
  EXPECT_EQ(t.models("occupancy"), (std::vector<std::string>{"fcn", "semapp2"}));
  EXPECT_EQ(t.values("occupancy", "fcn", "emd"), (std::vector<double>{10.0, 30.0}));
  EXPECT_NEAR(t.improvement("occupancy", "fcn", "semapp2", "kl"), 0.5, 1e-12);
  EXPECT_NEAR(t.improvement("occupancy", "fcn", "semapp2", "rkl"), 1.0 - 2.0 / 3.0, 1e-12);
  const std::string md = t.markdown("occupancy");
  EXPECT_THAT(md, HasSubstr("| model | KL | rKL | EMD (m) | scenes |"));
  EXPECT_THAT(md, HasSubstr("| fcn | 2.00 ± 1.41 | 3.00 ± 1.41 | 20.00 ± 14.14 | 2 |"));
  EXPECT_THAT(md, HasSubstr("| semapp2 | 1.00 ± 0.71 |"));
  EXPECT_THROW(t.values("stop", "fcn", "kl"), harc::InvalidArgument);
  EXPECT_THROW(t.values("occupancy", "fcn", "mse"), harc::InvalidArgument);
}

TEST(Evaluation, LeaveOneLayoutOutFolds) {
  const std::vector<std::string> groups = {"quad", "park", "quad", "plaza", "park", "plaza"};
  const auto folds = leave_one_group_out(groups);
  ASSERT_EQ(folds.size(), 3u);
  EXPECT_EQ(folds[0].held_out, "park");  // sorted order
  EXPECT_EQ(folds[0].test, (std::vector<std::size_t>{1, 4}));
  EXPECT_EQ(folds[0].validation, (std::vector<std::size_t>{3, 5}));  // plaza, next in order
  EXPECT_EQ(folds[0].train, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(folds[2].held_out, "quad");
  EXPECT_EQ(folds[2].validation, (std::vector<std::size_t>{1, 4}));  // wraps round to park
  for (const Fold& f : folds)
    EXPECT_EQ(f.train.size() + f.validation.size() + f.test.size(), groups.size());
  const auto two = leave_one_group_out({"a", "b", "a"});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_TRUE(two[0].validation.empty());
  EXPECT_EQ(two[0].train, (std::vector<std::size_t>{1}));
  EXPECT_THROW(leave_one_group_out({"a", "a"}), harc::InvalidArgument);
}
