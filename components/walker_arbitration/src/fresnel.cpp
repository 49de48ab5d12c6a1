#include "harc/walker_arbitration/fresnel.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>
#include <complex>

namespace harc::walker_arbitration {
namespace {

constexpr double kPi = M_PI;
// |a| below this uses the series in a; above, the Fresnel integrals (see the header). The
// recurrences for k = 1, 2 of the Fresnel branch multiply errors by |b/a| per order, the
// series costs more terms as |a| grows: at 8, both keep X_1, X_2 near 1e-15 for |b| ≤ 30.
constexpr double kSmallA = 8.0;
// Terms (|a|/2)ⁿ/n! of the series below this are dropped: at |a| < 8 that is n ≤ 37.
constexpr double kSeriesCutoff = 1e-18;
constexpr int kMaxSeriesTerms = 48;
constexpr int kMaxMoments = 3 + 2 * kMaxSeriesTerms;

// X_k(0, b, 0) and Y_k(0, b, 0) for k = 0..n−1 (n ≤ kMaxMoments), from
//   b X_k = sin b − k Y_{k−1},   b Y_k = k X_{k−1} − cos b   (k ≥ 1).
// Upwards the error is multiplied by k/|b| per step and downwards by |b|/k, so each index is
// reached from the side where the recurrence shrinks errors.
void moments_at_zero_a(double b, int n, double* x, double* y) {
  const double sb = std::sin(b);
  const double cb = std::cos(b);
  const double ab = std::fabs(b);
  if (b == 0.0) {
    x[0] = 1.0;
    y[0] = 0.0;
  } else {
    const double h = std::sin(b / 2);
    x[0] = sb / b;
    y[0] = 2.0 * h * h / b;  // (1 − cos b)/b without the cancellation
  }
  const int up_to = std::min(n - 1, static_cast<int>(std::floor(ab)));
  for (int k = 1; k <= up_to; ++k) {
    x[k] = (sb - k * y[k - 1]) / b;
    y[k] = (k * x[k - 1] - cb) / b;
  }
  if (up_to >= n - 1) return;
  // Downwards from an index high enough that starting from 0 costs nothing: the start error
  // (≤ 1/(top+1)) is multiplied by Π |b|/k < 1e-18 before reaching index n−1.
  int top = n - 1;
  for (double shrink = 1.0; shrink > 1e-18;) {
    ++top;
    shrink *= ab / top;
  }
  double xk = 0.0;
  double yk = 0.0;
  for (int k = top; k > up_to + 1; --k) {
    const double x_prev = (b * yk + cb) / k;
    const double y_prev = (sb - b * xk) / k;
    xk = x_prev;
    yk = y_prev;
    if (k - 1 < n) {
      x[k - 1] = xk;
      y[k - 1] = yk;
    }
  }
}

// X_k + iY_k (a, b, 0) = Σ_n (i a/2)ⁿ/n! · (X_{k+2n} + iY_{k+2n})(0, b, 0), for |a| < kSmallA.
FresnelMoments series_in_a(double a, double b) {
  double coef[kMaxSeriesTerms + 1];
  coef[0] = 1.0;
  int terms = 0;
  while (terms < kMaxSeriesTerms && std::fabs(coef[terms]) > kSeriesCutoff) {
    coef[terms + 1] = coef[terms] * (a / 2) / (terms + 1);
    ++terms;
  }
  double x0[kMaxMoments];
  double y0[kMaxMoments];
  moments_at_zero_a(b, 3 + 2 * terms, x0, y0);
  FresnelMoments m;
  for (int k = 0; k < 3; ++k) {
    double xs = 0.0;
    double ys = 0.0;
    // iⁿ cycles 1, i, −1, −i; summed from the smallest term up.
    for (int n = terms; n >= 0; --n) {
      const double xv = coef[n] * x0[k + 2 * n];
      const double yv = coef[n] * y0[k + 2 * n];
      switch (n % 4) {
        case 0: xs += xv, ys += yv; break;
        case 1: xs -= yv, ys += xv; break;
        case 2: xs -= xv, ys -= yv; break;
        default: xs += yv, ys -= xv; break;
      }
    }
    m.x[k] = xs;
    m.y[k] = ys;
  }
  return m;
}

// |a| ≥ kSmallA: completing the square for k = 0, integration by parts for k = 1, 2.
FresnelMoments through_fresnel(double a, double b) {
  // For a < 0: X_0(a, b) = X_0(−a, −b), Y_0(a, b) = −Y_0(−a, −b).
  const double sign = a > 0 ? 1.0 : -1.0;
  const double aa = std::fabs(a);
  const double bb = sign * b;
  const double z = std::sqrt(aa / kPi);
  const double w0 = bb / std::sqrt(kPi * aa);
  const Fresnel f0 = fresnel(w0);
  const Fresnel f1 = fresnel(w0 + z);
  const double dc = f1.c - f0.c;
  const double ds = f1.s - f0.s;
  const double g = -0.5 * bb * bb / aa;
  const double scale = 1.0 / z;  // √(π/|a|)
  const double cg = std::cos(g);
  const double sg = std::sin(g);
  FresnelMoments m;
  m.x[0] = scale * (cg * dc - sg * ds);
  m.y[0] = sign * scale * (sg * dc + cg * ds);
  const double s1 = std::sin(a / 2 + b);
  const double c1 = std::cos(a / 2 + b);
  m.x[1] = (s1 - b * m.x[0]) / a;
  m.y[1] = (1.0 - c1 - b * m.y[0]) / a;
  m.x[2] = (s1 - m.y[0] - b * m.x[1]) / a;
  m.y[2] = (m.x[0] - c1 - b * m.y[1]) / a;
  return m;
}

}  // namespace

Fresnel fresnel(double x) {
  HARC_THROW_UNLESS(std::isfinite(x), x);
  const double ax = std::fabs(x);
  Fresnel r;
  if (ax < 1.5) {
    // C = x Σ_m (−1)^m u^{2m}/((2m)!(4m+1)), S = x Σ_m (−1)^m u^{2m+1}/((2m+1)!(4m+3)),
    // u = π x²/2: one sequence uᵏ/k! feeds both.
    const double u = kPi / 2 * ax * ax;
    double term = 1.0;
    double c = 0.0;
    double s = 0.0;
    for (int k = 0; k < 80; ++k) {
      if (k > 0) term *= u / k;
      const double t = term / (2 * k + 1);
      switch (k % 4) {
        case 0: c += t; break;
        case 1: s += t; break;
        case 2: c -= t; break;
        default: s -= t; break;
      }
      if (k > 1 && term < 1e-18 * u) break;
    }
    r.c = ax * c;
    r.s = ax * s;
  } else {
    // erfc(z) = (2z/√π) e^{−z²} / (2z²+1 − 1·2/(2z²+5 − 3·4/(2z²+9 − …))), z = √π/2 (1−i) x:
    // 2z² + 1 = 1 − iπx², e^{−z²} = e^{iπx²/2}, 2z/√π = (1−i) x. Modified Lentz.
    using Complex = std::complex<double>;
    const double pix2 = kPi * ax * ax;
    Complex b(1.0, -pix2);
    Complex c = 1e300;
    Complex d = 1.0 / b;
    Complex h = d;
    for (int k = 1; k <= 500; ++k) {
      const double n = 2.0 * k - 1.0;
      const double an = -n * (n + 1.0);
      b += 4.0;
      d = 1.0 / (an * d + b);
      c = b + an / c;
      const Complex del = c * d;
      h *= del;
      if (std::fabs(del.real() - 1.0) + std::fabs(del.imag()) < 4e-16) break;
    }
    h *= Complex(ax, -ax);
    const Complex phase(std::cos(pix2 / 2), std::sin(pix2 / 2));
    const Complex cs = Complex(0.5, 0.5) * (1.0 - phase * h);
    r.c = cs.real();
    r.s = cs.imag();
  }
  if (x < 0) {
    r.c = -r.c;
    r.s = -r.s;
  }
  return r;
}

FresnelMoments generalized_fresnel(double a, double b, double c) {
  HARC_THROW_UNLESS(std::isfinite(a) && std::isfinite(b) && std::isfinite(c), a, b, c);
  const FresnelMoments m0 = std::fabs(a) < kSmallA ? series_in_a(a, b) : through_fresnel(a, b);
  if (c == 0.0) return m0;
  // e^{ic} (X + iY)
  const double cc = std::cos(c);
  const double sc = std::sin(c);
  FresnelMoments m;
  for (int k = 0; k < 3; ++k) {
    m.x[k] = cc * m0.x[k] - sc * m0.y[k];
    m.y[k] = sc * m0.x[k] + cc * m0.y[k];
  }
  return m;
}

}  // namespace harc::walker_arbitration
