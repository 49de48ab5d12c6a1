#include "harc/walker_arbitration/clothoid.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "harc/walker_arbitration/fresnel.hpp"
#include "quadrature.hpp"

using namespace harc::walker_arbitration;
using harc::walker_arbitration::test::GaussLegendre;

namespace {

/// The end point of a clothoid by quadrature of cos θ(s), sin θ(s): independent of the
/// Fresnel code the library evaluates it with.
Point2 integrate_end(const Clothoid& c) {
  static const GaussLegendre gl(20);
  const double turning =
      std::fabs(c.kappa()) * c.length() + 0.5 * std::fabs(c.dkappa()) * c.length() * c.length();
  const int panels = std::max(8, static_cast<int>(std::ceil(turning / 0.2)));
  auto theta = [&](double s) { return c.start().theta + c.kappa() * s + 0.5 * c.dkappa() * s * s; };
  return {c.start().x +
              gl.integrate([&](double s) { return std::cos(theta(s)); }, 0, c.length(), panels),
          c.start().y +
              gl.integrate([&](double s) { return std::sin(theta(s)); }, 0, c.length(), panels)};
}

struct Worst {
  double point = 0.0;       ///< |end − target| by the library's evaluation, m
  double quadrature = 0.0;  ///< |end − target| by independent quadrature, m
  double heading = 0.0;     ///< |wrap(θ_end − θ1)|, rad
  int iterations = 0;
};

/// Fits start → end and checks both ways of reaching the end against the target, within
/// `tolerance` plus `per_metre` times the curve's length.
void check_fit(const Pose2& start, const Pose2& end, Worst& worst, double tolerance = 1e-9,
               double per_metre = 0.0) {
  const G1Fit fit = fit_g1(start, end);
  tolerance += per_metre * fit.curve.length();
  const CurveState e = fit.curve.end();
  const Point2 q = integrate_end(fit.curve);
  const double point = std::hypot(e.x - end.x, e.y - end.y);
  const double quad = std::hypot(q.x - end.x, q.y - end.y);
  const double heading = std::fabs(wrap_angle(e.theta - end.theta));
  EXPECT_LT(point, tolerance) << start.x << "," << start.y << "," << start.theta << " -> " << end.x
                              << "," << end.y << "," << end.theta;
  EXPECT_LT(quad, tolerance) << start.x << "," << start.y << "," << start.theta << " -> " << end.x
                             << "," << end.y << "," << end.theta;
  EXPECT_LT(heading, 1e-12);
  EXPECT_GT(fit.curve.length(), 0.0);
  EXPECT_EQ(fit.curve.start().theta, start.theta);
  worst.point = std::max(worst.point, point);
  worst.quadrature = std::max(worst.quadrature, quad);
  worst.heading = std::max(worst.heading, heading);
  worst.iterations = std::max(worst.iterations, fit.iterations);
}

void report(const char* name, const Worst& w) {
  std::printf("%s: worst end point %.3g m (quadrature %.3g m), heading %.3g rad, %d Newton its\n",
              name, w.point, w.quadrature, w.heading, w.iterations);
}

}  // namespace

TEST(Clothoid, StraightSegment) {
  const Pose2 start{1.0, 2.0, 0.3};
  const Pose2 end{1.0 + 5 * std::cos(0.3), 2.0 + 5 * std::sin(0.3), 0.3};
  const G1Fit fit = fit_g1(start, end);
  EXPECT_NEAR(fit.curve.kappa(), 0.0, 1e-15);
  EXPECT_NEAR(fit.curve.dkappa(), 0.0, 1e-15);
  EXPECT_NEAR(fit.curve.length(), 5.0, 1e-14);
  const CurveState mid = fit.curve.at(2.5);
  EXPECT_NEAR(mid.x, 1.0 + 2.5 * std::cos(0.3), 1e-14);
  EXPECT_NEAR(mid.y, 2.0 + 2.5 * std::sin(0.3), 1e-14);
}

TEST(Clothoid, CircleArcs) {
  // From the origin heading east on a circle of radius 2, turning β (left for β > 0).
  const double radius = 2.0;
  for (double beta : {0.1, 1.0, M_PI / 2, 3.0, M_PI + 0.5, 2 * M_PI - 0.1, -0.7, -2.5, -6.0}) {
    const double side = beta > 0 ? 1.0 : -1.0;
    const double turn = std::fabs(beta);
    const Pose2 end{radius * std::sin(turn), side * radius * (1 - std::cos(turn)), beta};
    const G1Fit fit = fit_g1(Pose2{0, 0, 0}, end);
    EXPECT_NEAR(fit.curve.kappa(), side / radius, 1e-12) << beta;
    EXPECT_NEAR(fit.curve.dkappa(), 0.0, 1e-12) << beta;
    EXPECT_NEAR(fit.curve.length(), radius * turn, 1e-11) << beta;
    EXPECT_NEAR(fit.curve.theta_end(), beta, 1e-12) << beta;
    // Every point on the circle centred at (0, side·R).
    for (const CurveState& p : fit.curve.sample(0.05)) {
      EXPECT_NEAR(std::hypot(p.x, p.y - side * radius), radius, 1e-12);
    }
  }
}

TEST(Clothoid, SymmetricSFromTheEulerSpiral) {
  // The Euler spiral κ(u) = κ′u for u ∈ [−L/2, L/2] is point-symmetric about its inflection:
  // in its own frame the ends are ±√(π/κ′)(C(w), S(w)), w = (L/2)√(κ′/π), both at heading
  // κ′L²/8. Fitted between them it must come back as κ0 = −κ′L/2, sharpness κ′, length L.
  for (double dk : {0.05, 0.8, 3.0}) {
    for (double len : {0.5, 2.0, 4.0}) {
      const double w = 0.5 * len * std::sqrt(dk / M_PI);
      const Fresnel f = fresnel(w);
      const double scale = std::sqrt(M_PI / dk);
      const double heading = dk * len * len / 8;
      if (heading >= M_PI) continue;  // beyond the wrapped problem the paper solves
      const G1Fit fit = fit_g1(Pose2{-scale * f.c, -scale * f.s, heading},
                               Pose2{scale * f.c, scale * f.s, heading});
      EXPECT_NEAR(fit.curve.dkappa(), dk, 1e-10 * dk) << dk << " " << len;
      EXPECT_NEAR(fit.curve.kappa(), -dk * len / 2, 1e-10) << dk << " " << len;
      EXPECT_NEAR(fit.curve.length(), len, 1e-10) << dk << " " << len;
      const CurveState mid = fit.curve.at(fit.curve.length() / 2);
      EXPECT_NEAR(mid.x, 0.0, 1e-12);
      EXPECT_NEAR(mid.y, 0.0, 1e-12);
      EXPECT_NEAR(mid.kappa, 0.0, 1e-10);
    }
  }
}

TEST(Clothoid, RandomPairsHitEndPointAndHeading) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> pos(-5.0, 5.0);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  Worst worst;
  int tried = 0;
  while (tried < 4000) {
    const Pose2 start{pos(rng), pos(rng), ang(rng)};
    const Pose2 end{pos(rng), pos(rng), ang(rng)};
    if (std::hypot(end.x - start.x, end.y - start.y) < 1e-3) continue;
    check_fit(start, end, worst);
    ++tried;
  }
  report("random", worst);
  EXPECT_LE(worst.iterations, 6);  // "very few iterations in all configurations"
}

TEST(Clothoid, NearlyDegenerateCases) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  auto tiny = [&](double lo_exp, double hi_exp) {
    const double e = std::pow(10.0, lo_exp + (hi_exp - lo_exp) * unit(rng));
    return unit(rng) < 0.5 ? -e : e;
  };
  auto around = [&](double phi0, double phi1, Worst& worst, double tolerance,
                    double per_metre = 0) {
    // Chord from (0.3, −0.2) along φ, length r; headings φ + φ0, φ + φ1.
    const double phi = ang(rng);
    const double r = 0.2 + 5 * unit(rng);
    check_fit(Pose2{0.3, -0.2, phi + phi0},
              Pose2{0.3 + r * std::cos(phi), -0.2 + r * std::sin(phi), phi + phi1}, worst,
              tolerance, per_metre);
  };
  auto near_pi = [&] { return M_PI - std::fabs(tiny(-10, -1)); };
  Worst straight, circle, loop, giant, exact;
  for (int i = 0; i < 600; ++i) {
    around(tiny(-14, -2), tiny(-14, -2), straight, 1e-9);  // nearly a straight line
    const double p0 = ang(rng);
    around(p0, -p0 + tiny(-14, -3), circle, 1e-9);  // nearly a circle arc
    // Both ends pointing back along the chord, on the same side: the curve turns a full loop.
    const double side = unit(rng) < 0.5 ? 1.0 : -1.0;
    around(side * near_pi(), side * near_pi(), loop, 1e-9);
    // On opposite sides: an arc turning nearly 2π, of radius ~ r/ε (up to 1e10 m here): hit
    // relative to its length (the quadrature's own rounding grows with it too).
    around(side * near_pi(), -side * near_pi(), giant, 0.0, 1e-14);
  }
  // Exactly degenerate: straight, half circles, headings at ±π.
  for (double phi0 : {0.0, M_PI / 2, -M_PI / 2, M_PI, -M_PI}) {
    for (double phi1 : {0.0, M_PI / 2, -M_PI / 2, M_PI, -M_PI}) around(phi0, phi1, exact, 1e-9);
  }
  report("nearly straight", straight);
  report("nearly circle", circle);
  report("nearly a full loop", loop);
  report("nearly a full circle", giant);
  report("exactly degenerate", exact);
  EXPECT_LE(std::max({straight.iterations, circle.iterations, loop.iterations, exact.iterations}),
            8);
}

TEST(Clothoid, ScaleInvariance) {
  // The same shape at chords from 1 µm to 1 km: relative accuracy is kept.
  Worst worst;
  for (double r : {1e-6, 1e-3, 1.0, 1e3}) {
    for (double phi0 : {0.3, -2.0, 3.1}) {
      Worst one;
      check_fit(Pose2{0, 0, phi0}, Pose2{r, 0, -1.1}, one, 1e-12 * std::max(r, 1.0) + 1e-15);
    }
  }
}

TEST(Clothoid, SensitivityMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_real_distribution<double> ang(-2.8, 2.8);
  constexpr double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    Pose2 a{pos(rng), pos(rng), 0};
    Pose2 b{pos(rng), pos(rng), 0};
    if (std::hypot(b.x - a.x, b.y - a.y) < 0.1) continue;
    const double phi = std::atan2(b.y - a.y, b.x - a.x);
    a.theta = phi + ang(rng);
    b.theta = phi + ang(rng);
    const G1Fit fit = fit_g1(a, b);
    for (int q = 0; q < 2; ++q) {
      Pose2 ap = a, am = a, bp = b, bm = b;
      (q == 0 ? ap : bp).theta += h;
      (q == 0 ? am : bm).theta -= h;
      const Clothoid plus = fit_g1(ap, bp).curve;
      const Clothoid minus = fit_g1(am, bm).curve;
      const double dl = (plus.length() - minus.length()) / (2 * h);
      const double dk = (plus.kappa() - minus.kappa()) / (2 * h);
      const double ddk = (plus.dkappa() - minus.dkappa()) / (2 * h);
      EXPECT_NEAR(fit.sensitivity.length[q], dl, 1e-6 * (1 + std::fabs(dl))) << i << " q=" << q;
      EXPECT_NEAR(fit.sensitivity.kappa[q], dk, 1e-6 * (1 + std::fabs(dk))) << i << " q=" << q;
      EXPECT_NEAR(fit.sensitivity.dkappa[q], ddk, 1e-6 * (1 + std::fabs(ddk))) << i << " q=" << q;
    }
  }
}

TEST(Clothoid, SampleCoversTheCurveAtTheStep) {
  const Clothoid c(Pose2{1, 1, 0.5}, 0.2, -0.1, 3.05);
  const std::vector<CurveState> s = c.sample(0.1);
  ASSERT_EQ(s.size(), 32u);  // 0, 0.1, …, 3.0 and 3.05
  EXPECT_EQ(s.front().s, 0.0);
  EXPECT_EQ(s.back().s, 3.05);
  for (std::size_t i = 1; i + 1 < s.size(); ++i) EXPECT_NEAR(s[i].s - s[i - 1].s, 0.1, 1e-12);
  for (const CurveState& p : s) {
    EXPECT_NEAR(p.kappa, 0.2 - 0.1 * p.s, 1e-15);
    EXPECT_NEAR(p.theta, 0.5 + 0.2 * p.s - 0.05 * p.s * p.s, 1e-15);
  }
  // A step that divides the length: the end appears once.
  const Clothoid d(Pose2{0, 0, 0}, 0.0, 0.0, 1.0);
  EXPECT_EQ(d.sample(0.25).size(), 5u);
  EXPECT_EQ(d.sample(2.0).size(), 2u);
}

TEST(Clothoid, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fit_g1(Pose2{nan, 0, 0}, Pose2{1, 0, 0}), harc::InvalidArgument);
  EXPECT_THROW(fit_g1(Pose2{0, 0, 0}, Pose2{1, 0, inf}), harc::InvalidArgument);
  EXPECT_THROW(fit_g1(Pose2{2, 3, 0}, Pose2{2, 3, 1}), harc::InvalidArgument);
  EXPECT_THROW(fit_g1(Pose2{2, 3, 0}, Pose2{2 + 1e-10, 3, 1}), harc::InvalidArgument);
  EXPECT_THROW(Clothoid(Pose2{0, 0, 0}, 0, 0, -1), harc::InvalidArgument);
  EXPECT_THROW(Clothoid(Pose2{0, 0, 0}, nan, 0, 1), harc::InvalidArgument);
  const Clothoid c(Pose2{0, 0, 0}, 0.1, 0, 1);
  EXPECT_THROW(c.at(-1e-9), harc::InvalidArgument);
  EXPECT_THROW(c.at(1.0 + 1e-9), harc::InvalidArgument);
  EXPECT_THROW(c.at(nan), harc::InvalidArgument);
  EXPECT_THROW(c.sample(0.0), harc::InvalidArgument);
  EXPECT_THROW(c.sample(nan), harc::InvalidArgument);
  EXPECT_THROW(c.sample(1e-7), harc::InvalidArgument);  // 10 million samples: over the bound
  try {
    fit_g1(Pose2{2, 3, 0}, Pose2{2, 3, 1});
    FAIL();
  } catch (const harc::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("r >= kMinChord"), std::string::npos) << e.what();
  }
}
