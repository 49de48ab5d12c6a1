#include "harc/walker_arbitration/clothoid_spline.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

using namespace harc::walker_arbitration;

namespace {

/// A PRM-like path: a random walk with steps of 0.4–2.5 m turning up to ±80° at each node.
std::vector<Point2> random_path(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> step(0.4, 2.5);
  std::uniform_real_distribution<double> turn(-1.4, 1.4);
  std::uniform_real_distribution<double> start(-M_PI, M_PI);
  std::vector<Point2> p{{0.0, 0.0}};
  double heading = start(rng);
  for (int i = 1; i < n; ++i) {
    const double d = step(rng);
    p.push_back({p.back().x + d * std::cos(heading), p.back().y + d * std::sin(heading)});
    heading += turn(rng);
  }
  return p;
}

/// Interpolation, G1 and G2 at every node, checked through the public evaluation API.
void expect_through_points_g2(const G2Fit& fit, const std::vector<Point2>& p, double jump_tol) {
  const auto& seg = fit.spline.segments();
  ASSERT_EQ(seg.size(), p.size() - 1);
  double s = 0.0;
  for (std::size_t j = 0; j < seg.size(); ++j) {
    const CurveState a = fit.spline.at(s);
    EXPECT_NEAR(a.x, p[j].x, 1e-9);
    EXPECT_NEAR(a.y, p[j].y, 1e-9);
    s += seg[j].length();
    const CurveState e = seg[j].end();
    EXPECT_NEAR(e.x, p[j + 1].x, 1e-9);
    EXPECT_NEAR(e.y, p[j + 1].y, 1e-9);
    if (j + 1 < seg.size()) {
      EXPECT_NEAR(e.theta, seg[j + 1].start().theta, 1e-9);
      EXPECT_NEAR(seg[j].kappa_end(), seg[j + 1].kappa(), jump_tol) << "node " << j + 1;
      // Either side of the node, by arc length along the whole spline.
      const double eps = 1e-7;
      const CurveState before = fit.spline.at(s - eps);
      const CurveState after = fit.spline.at(s + eps);
      EXPECT_NEAR(before.kappa, after.kappa,
                  jump_tol + eps * (std::fabs(seg[j].dkappa()) + std::fabs(seg[j + 1].dkappa())));
      EXPECT_NEAR(before.theta, after.theta, 1e-6);
      EXPECT_NEAR(std::hypot(after.x - before.x, after.y - before.y), 2 * eps, 1e-12);
    }
  }
  EXPECT_NEAR(s, fit.spline.length(), 1e-9);
  const CurveState last = fit.spline.at(fit.spline.length());
  EXPECT_NEAR(last.x, p.back().x, 1e-9);
  EXPECT_NEAR(last.y, p.back().y, 1e-9);
}

}  // namespace

TEST(ClothoidSpline, TwoPointsWithBothHeadingsIsTheG1Fit) {
  const G2Fit fit = fit_g2_spline({{0, 0}, {3, 1}}, SplineEnds{0.5, -0.4});
  const G1Fit g1 = fit_g1(Pose2{0, 0, 0.5}, Pose2{3, 1, -0.4});
  ASSERT_TRUE(fit.g2);
  ASSERT_EQ(fit.spline.segments().size(), 1u);
  EXPECT_DOUBLE_EQ(fit.spline.segments()[0].kappa(), g1.curve.kappa());
  EXPECT_DOUBLE_EQ(fit.spline.segments()[0].dkappa(), g1.curve.dkappa());
  EXPECT_DOUBLE_EQ(fit.spline.length(), g1.curve.length());
}

TEST(ClothoidSpline, TwoPointsWithAFreeEndAreACircleArcOrALine) {
  const double chord = std::atan2(1.0, 3.0);
  const G2Fit start_given = fit_g2_spline({{0, 0}, {3, 1}}, SplineEnds{0.9, std::nullopt});
  EXPECT_NEAR(start_given.spline.segments()[0].dkappa(), 0.0, 1e-12);
  EXPECT_NEAR(start_given.spline.at(start_given.spline.length()).theta, 2 * chord - 0.9, 1e-12);
  const G2Fit end_given = fit_g2_spline({{0, 0}, {3, 1}}, SplineEnds{std::nullopt, -1.2});
  EXPECT_NEAR(end_given.spline.segments()[0].dkappa(), 0.0, 1e-12);
  EXPECT_NEAR(end_given.spline.segments()[0].start().theta, 2 * chord + 1.2, 1e-12);
  const G2Fit free = fit_g2_spline({{0, 0}, {3, 1}});
  EXPECT_NEAR(free.spline.segments()[0].kappa(), 0.0, 1e-15);
  EXPECT_NEAR(free.spline.length(), std::hypot(3.0, 1.0), 1e-14);
}

TEST(ClothoidSpline, CollinearPointsGiveAStraightLine) {
  const std::vector<Point2> p{{0, 0}, {1, 0.5}, {3, 1.5}, {3.5, 1.75}, {6, 3}};
  const G2Fit fit = fit_g2_spline(p);
  ASSERT_TRUE(fit.g2);
  for (const Clothoid& c : fit.spline.segments()) {
    EXPECT_NEAR(c.kappa(), 0.0, 1e-12);
    EXPECT_NEAR(c.dkappa(), 0.0, 1e-12);
    EXPECT_NEAR(c.start().theta, std::atan2(0.5, 1.0), 1e-12);
  }
  EXPECT_NEAR(fit.spline.length(), std::hypot(6.0, 3.0), 1e-12);
  EXPECT_NEAR(fit.spline.jerk(), 0.0, 1e-20);
}

TEST(ClothoidSpline, ConcyclicPointsGiveTheCircle) {
  // Points on a circle of radius 3 at uneven angles: the zero-jerk G2 spline is the circle.
  std::vector<Point2> p;
  for (double a : {0.0, 0.4, 1.1, 1.5, 2.6, 3.0, 4.2})
    p.push_back({3 * std::cos(a), 3 * std::sin(a)});
  const G2Fit fit = fit_g2_spline(p);
  ASSERT_TRUE(fit.g2);
  for (const Clothoid& c : fit.spline.segments()) {
    EXPECT_NEAR(c.kappa(), 1.0 / 3.0, 1e-9);
    EXPECT_NEAR(c.dkappa(), 0.0, 1e-9);
  }
  EXPECT_NEAR(fit.spline.length(), 3 * 4.2, 1e-8);
  EXPECT_NEAR(fit.spline.at(0).theta, M_PI / 2, 1e-9);
}

TEST(ClothoidSpline, RandomSplinesAreG2AtEveryNode) {
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<int> count(3, 25);
  std::uniform_real_distribution<double> heading(-0.6, 0.6);
  int splines = 0;
  int not_g2 = 0;
  double worst_jump = 0.0;
  int worst_iterations = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<Point2> p = random_path(rng, count(rng));
    const double first = std::atan2(p[1].y - p[0].y, p[1].x - p[0].x);
    const std::size_t n = p.size();
    const double last = std::atan2(p[n - 1].y - p[n - 2].y, p[n - 1].x - p[n - 2].x);
    // All four end conditions: free/free, given/free, free/given, given/given.
    const SplineEnds ends[] = {{std::nullopt, std::nullopt},
                               {first + heading(rng), std::nullopt},
                               {std::nullopt, last + heading(rng)},
                               {first + heading(rng), last + heading(rng)}};
    for (const SplineEnds& e : ends) {
      const G2Fit fit = fit_g2_spline(p, e);
      ++splines;
      if (!fit.g2) {
        ++not_g2;
        ADD_FAILURE() << "not G2 (jump " << fit.max_curvature_jump << ") trial " << trial;
        continue;
      }
      expect_through_points_g2(fit, p, 1e-9);
      EXPECT_LE(fit.max_curvature_jump, 1e-10);
      if (e.start_heading) {
        EXPECT_DOUBLE_EQ(fit.spline.at(0).theta, *e.start_heading);
      }
      if (e.end_heading) {
        EXPECT_NEAR(wrap_angle(fit.spline.at(fit.spline.length()).theta - *e.end_heading), 0.0,
                    1e-12);
      }
      worst_jump = std::max(worst_jump, fit.max_curvature_jump);
      worst_iterations = std::max(worst_iterations, fit.iterations);
    }
  }
  std::printf("%d splines, %d not G2, worst curvature jump %.3g 1/m, most Newton iterations %d\n",
              splines, not_g2, worst_jump, worst_iterations);
}

TEST(ClothoidSpline, FreeEndsMinimiseTheJerk) {
  // Moving an optimal free end heading either way (and re-solving the rest) costs jerk, as
  // long as the move stays within π/2 of the end chord, the box the free ends are kept in.
  std::mt19937_64 rng(99);
  int interior = 0;
  int at_bound = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<Point2> p = random_path(rng, 6);
    const std::size_t n = p.size();
    const G2Fit best = fit_g2_spline(p);
    ASSERT_TRUE(best.g2);
    const double th0 = best.spline.at(0).theta;
    const double th1 = best.spline.at(best.spline.length()).theta;
    const double chord0 = std::atan2(p[1].y - p[0].y, p[1].x - p[0].x);
    const double chord1 = std::atan2(p[n - 1].y - p[n - 2].y, p[n - 1].x - p[n - 2].x);
    auto inside = [](double theta, double chord) {
      return std::fabs(wrap_angle(theta - chord)) <= M_PI / 2 + 1e-12;
    };
    EXPECT_TRUE(inside(th0, chord0) && inside(th1, chord1)) << trial;
    for (double d : {-0.02, 0.02}) {
      for (int end = 0; end < 2; ++end) {
        const SplineEnds e = end == 0 ? SplineEnds{th0 + d, th1} : SplineEnds{th0, th1 + d};
        if (!inside(end == 0 ? th0 + d : th1 + d, end == 0 ? chord0 : chord1)) {
          ++at_bound;
          continue;
        }
        ++interior;
        const G2Fit moved = fit_g2_spline(p, e);
        if (!moved.g2) continue;
        EXPECT_GE(moved.spline.jerk(), best.spline.jerk() * (1 - 1e-9)) << trial;
      }
    }
    // With the ends at the optimum given, the same spline comes back.
    const G2Fit fixed = fit_g2_spline(p, SplineEnds{th0, th1});
    EXPECT_NEAR(fixed.spline.jerk(), best.spline.jerk(), 1e-9 * (1 + best.spline.jerk()));
  }
  std::printf("%d perturbations checked, %d would leave the box\n", interior, at_bound);
  EXPECT_GT(interior, 40);
}

TEST(ClothoidSpline, SampleWalksTheSplineAtTheStep) {
  const G2Fit fit = fit_g2_spline({{0, 0}, {2, 1}, {4, 0}, {6, 1.5}});
  ASSERT_TRUE(fit.g2);
  const std::vector<CurveState> s = fit.spline.sample(0.1);
  EXPECT_EQ(s.front().s, 0.0);
  EXPECT_EQ(s.back().s, fit.spline.length());
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double ds = s[i].s - s[i - 1].s;
    EXPECT_GT(ds, 0.0);
    EXPECT_LE(ds, 0.1 + 1e-12);
    // A chord is never longer than its arc, and on these gentle curves barely shorter.
    const double chord = std::hypot(s[i].x - s[i - 1].x, s[i].y - s[i - 1].y);
    EXPECT_LE(chord, ds + 1e-12);
    EXPECT_GE(chord, ds * 0.999);
  }
}

TEST(ClothoidSpline, DoublingBackIsReportedNotThrown) {
  // The path reverses onto itself: whatever the solver manages, the answer is a continuous
  // path through the points and `g2` says whether its curvature is continuous.
  const std::vector<Point2> p{{0, 0}, {2, 0}, {0, 1e-3}, {2, 2e-3}};
  const G2Fit fit = fit_g2_spline(p);
  EXPECT_EQ(fit.g2, fit.max_curvature_jump <= G2Options{}.curvature_tolerance);
  ASSERT_EQ(fit.spline.segments().size(), 3u);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(fit.spline.segments()[j].end().x, p[j + 1].x, 1e-9);
    EXPECT_NEAR(fit.spline.segments()[j].end().y, p[j + 1].y, 1e-9);
  }
}

TEST(ClothoidSpline, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_g2_spline({{0, 0}}), harc::InvalidArgument);
  EXPECT_THROW(fit_g2_spline({}), harc::InvalidArgument);
  EXPECT_THROW(fit_g2_spline({{0, 0}, {nan, 1}}), harc::InvalidArgument);
  EXPECT_THROW(fit_g2_spline({{0, 0}, {1, 1}, {1, 1}, {2, 0}}), harc::InvalidArgument);
  EXPECT_THROW(fit_g2_spline({{0, 0}, {1, 1}}, SplineEnds{nan, std::nullopt}),
               harc::InvalidArgument);
  EXPECT_THROW(fit_g2_spline({{0, 0}, {1, 1}}, SplineEnds{}, G2Options{0.0, 10, 10}),
               harc::InvalidArgument);
  std::vector<Point2> many(kMaxSplinePoints + 1);
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = {static_cast<double>(i), 0.0};
  EXPECT_THROW(fit_g2_spline(many), harc::InvalidArgument);
  // A chain whose pieces do not meet.
  EXPECT_THROW(
      ClothoidSpline({Clothoid(Pose2{0, 0, 0}, 0, 0, 1), Clothoid(Pose2{1.1, 0, 0}, 0, 0, 1)}),
      harc::InvalidArgument);
  EXPECT_THROW(
      ClothoidSpline({Clothoid(Pose2{0, 0, 0}, 0, 0, 1), Clothoid(Pose2{1, 0, 0.1}, 0, 0, 1)}),
      harc::InvalidArgument);
  EXPECT_THROW(ClothoidSpline(std::vector<Clothoid>{}), harc::InvalidArgument);
  const ClothoidSpline line({Clothoid(Pose2{0, 0, 0}, 0, 0, 1), Clothoid(Pose2{1, 0, 0}, 0, 0, 1)});
  EXPECT_THROW(line.at(2.0 + 1e-9), harc::InvalidArgument);
  EXPECT_THROW(line.at(-1e-9), harc::InvalidArgument);
  EXPECT_THROW(line.sample(0.0), harc::InvalidArgument);
  EXPECT_EQ(line.at(1.5).x, 1.5);
}
