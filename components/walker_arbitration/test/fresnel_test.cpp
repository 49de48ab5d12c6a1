#include "harc/walker_arbitration/fresnel.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "quadrature.hpp"

using namespace harc::walker_arbitration;
using harc::walker_arbitration::test::GaussLegendre;

namespace {

const GaussLegendre& rule() {
  static const GaussLegendre gl(20);
  return gl;
}

// Panels so that the phase moves at most 0.25 rad per 20-point panel: the rule is then exact
// to rounding.
int panels_for(double phase_range) {
  return std::max(4, static_cast<int>(std::ceil(phase_range / 0.25)));
}

}  // namespace

TEST(Fresnel, TableValues) {
  // Abramowitz & Stegun, Table 7.7 (10 digits).
  EXPECT_NEAR(fresnel(1.0).c, 0.7798934004, 1e-10);
  EXPECT_NEAR(fresnel(1.0).s, 0.4382591474, 1e-10);
  EXPECT_NEAR(fresnel(2.0).c, 0.4882534061, 1e-10);
  EXPECT_NEAR(fresnel(2.0).s, 0.3434156784, 1e-10);
  EXPECT_EQ(fresnel(0.0).c, 0.0);
  EXPECT_EQ(fresnel(0.0).s, 0.0);
}

TEST(Fresnel, MatchesQuadratureOnBothSidesOfTheSeriesBoundary) {
  std::vector<double> xs{1e-8, 1e-3, 0.3, 1.0, 1.5 - 1e-12, 1.5, 1.5 + 1e-12, 2.2, 4.0, 7.77, 12.5};
  for (double x = 0.05; x < 9.0; x += 0.137) xs.push_back(x);
  double worst = 0.0;
  for (double x : xs) {
    const double c = rule().integrate([](double t) { return std::cos(M_PI / 2 * t * t); }, 0, x,
                                      panels_for(M_PI / 2 * x * x));
    const double s = rule().integrate([](double t) { return std::sin(M_PI / 2 * t * t); }, 0, x,
                                      panels_for(M_PI / 2 * x * x));
    const Fresnel f = fresnel(x);
    worst = std::max({worst, std::fabs(f.c - c), std::fabs(f.s - s)});
    const Fresnel g = fresnel(-x);
    EXPECT_EQ(g.c, -f.c) << x;
    EXPECT_EQ(g.s, -f.s) << x;
  }
  EXPECT_LT(worst, 1e-14);
}

TEST(Fresnel, ApproachesOneHalfLikeTheAsymptote) {
  // C(x) = 1/2 + sin(πx²/2)/(πx) + O(x⁻³), S(x) = 1/2 − cos(πx²/2)/(πx) + O(x⁻³).
  for (double x : {50.0, 333.3, 1000.0}) {
    const double u = M_PI / 2 * x * x;
    const Fresnel f = fresnel(x);
    EXPECT_NEAR(f.c, 0.5 + std::sin(u) / (M_PI * x), 1.0 / (x * x * x)) << x;
    EXPECT_NEAR(f.s, 0.5 - std::cos(u) / (M_PI * x), 1.0 / (x * x * x)) << x;
  }
}

TEST(Fresnel, RejectsNonFinite) {
  EXPECT_THROW(fresnel(std::numeric_limits<double>::quiet_NaN()), harc::InvalidArgument);
  EXPECT_THROW(fresnel(std::numeric_limits<double>::infinity()), harc::InvalidArgument);
  EXPECT_THROW(generalized_fresnel(std::numeric_limits<double>::quiet_NaN(), 0, 0),
               harc::InvalidArgument);
  EXPECT_THROW(generalized_fresnel(0, 0, std::numeric_limits<double>::infinity()),
               harc::InvalidArgument);
}

TEST(GeneralizedFresnel, MatchesQuadratureOverEveryBranch) {
  // a: zero, the series (|a| < 1) up to its edge, the Fresnel branch from its edge on; b:
  // zero, small (upward/downward recurrences meet), large; c rotates.
  const std::vector<double> as{0.0,   1e-12, -1e-7, 0.01,  -0.3,  0.999999, 1.0,   1.999, 2.001,
                               3.999, 4.001, 7.999, 8.001, -12.0, 1.999,    2.001, 3.999, 4.001,
                               7.999, 8.001, -12.0, 1.999, 2.001, 3.999,    4.001, 7.999, 8.001,
                               -12.0, 1.999, 2.001, 3.999, 4.001, 7.999,    8.001, -12.0, -1.0,
                               1.001, 3.0,   -7.5,  40.0,  -250.0};
  const std::vector<double> bs{0.0, 1e-10, -1e-4, 0.5, -1.0, 2.7, -6.3, 12.0, -30.0, 80.0};
  const std::vector<double> cs{0.0, 0.7, -2.9};
  double worst[3] = {0.0, 0.0, 0.0};
  for (double a : as) {
    for (double b : bs) {
      for (double c : cs) {
        const FresnelMoments m = generalized_fresnel(a, b, c);
        const int panels = panels_for(std::fabs(a) / 2 + std::fabs(b));
        for (int k = 0; k < 3; ++k) {
          auto psi = [&](double t) { return a * t * t / 2 + b * t + c; };
          const double x = rule().integrate(
              [&](double t) { return std::pow(t, k) * std::cos(psi(t)); }, 0, 1, panels);
          const double y = rule().integrate(
              [&](double t) { return std::pow(t, k) * std::sin(psi(t)); }, 0, 1, panels);
          const double err = std::max(std::fabs(m.x[k] - x), std::fabs(m.y[k] - y));
          worst[k] = std::max(worst[k], err);
          // X_1, X_2 of the Fresnel branch carry |b/a| per order (b = 80 at a = 8: 3e-13).
          const double tolerance = k == 0 ? 5e-15 : (std::fabs(b) <= 30 ? 2e-14 : 1e-12);
          EXPECT_LT(err, tolerance) << "k=" << k << " a=" << a << " b=" << b << " c=" << c;
        }
      }
    }
  }
  std::printf("worst absolute error: X0/Y0 %.3g, X1/Y1 %.3g, X2/Y2 %.3g\n", worst[0], worst[1],
              worst[2]);
}

TEST(GeneralizedFresnel, ClosedFormsAtZeroA) {
  // X_0(0, b, 0) = sin b / b, Y_0(0, b, 0) = (1 − cos b)/b, X_1(0, 0, 0) = 1/2, X_2 = 1/3.
  const FresnelMoments m = generalized_fresnel(0, 2.0, 0);
  EXPECT_NEAR(m.x[0], std::sin(2.0) / 2.0, 1e-16);
  EXPECT_NEAR(m.y[0], (1 - std::cos(2.0)) / 2.0, 1e-16);
  const FresnelMoments z = generalized_fresnel(0, 0, 0);
  EXPECT_DOUBLE_EQ(z.x[0], 1.0);
  EXPECT_DOUBLE_EQ(z.x[1], 0.5);
  EXPECT_DOUBLE_EQ(z.x[2], 1.0 / 3.0);
  EXPECT_EQ(z.y[0], 0.0);
}
