#pragma once
// Fresnel integrals and the generalised Fresnel integrals a clothoid is made of
// (Bertolazzi & Frego, "Fast and accurate clothoid fitting", Math. Methods Appl. Sci. 38(5),
// 2015, arXiv:1209.0910, §3 "Accurate computation of Fresnel related integrals"):
//
//   C(x) = ∫₀ˣ cos(π t²/2) dt,            S(x) = ∫₀ˣ sin(π t²/2) dt,
//   X_k(a,b,c) = ∫₀¹ tᵏ cos(a t²/2 + b t + c) dt,   Y_k(a,b,c) = ∫₀¹ tᵏ sin(a t²/2 + b t + c) dt.
//
// A clothoid from (x0, y0, θ0) with curvature κ0 and sharpness κ′ is, at arc length s,
// x(s) = x0 + s X_0(κ′s², κ0 s, θ0), y(s) = y0 + s Y_0(κ′s², κ0 s, θ0).
//
// How each is computed (absolute error against quadrature, test/fresnel_test.cpp: X_0, Y_0
// below 5e-15, X_1, X_2 below 2e-14 for |b| ≤ 30 and 3e-13 at |b| = 80):
//  - C, S: power series for |x| < 1.5, else the continued fraction of erfc
//    (C + iS = (1+i)/2 · erf(√π/2 (1−i) x)), evaluated with the modified Lentz method;
//  - X_k, Y_k for |a| ≥ 8: completing the square, X_0 + iY_0 = √(π/a) e^{−ib²/2a}
//    [(C + iS)(w1) − (C + iS)(w0)], w0 = b/√(πa), w1 = w0 + √(a/π) (a < 0 by conjugation),
//    then k = 1, 2 by integration by parts: a X_{k+1} + b X_k = sin ψ(1) − [k=0] sin c − k Y_{k−1}
//    and a Y_{k+1} + b Y_k = −cos ψ(1) + [k=0] cos c + k X_{k−1}, ψ(t) = a t²/2 + b t + c;
//  - |a| < 8 (nearly straight lines and circle arcs, where the formula above cancels): the
//    series X_k + iY_k = Σ_n (i a/2)ⁿ/n! · (X_{k+2n} + iY_{k+2n})(0, b, c), the a = 0 moments
//    by recurrence upwards for k ≤ |b| and downwards (where it is stable) for k > |b|.

#include <array>

namespace harc::walker_arbitration {

struct Fresnel {
  double c = 0.0;  ///< C(x)
  double s = 0.0;  ///< S(x)
};

/// C(x) and S(x), odd in x. @throws InvalidArgument for a non-finite x.
Fresnel fresnel(double x);

/// X_k and Y_k for k = 0, 1, 2.
struct FresnelMoments {
  std::array<double, 3> x{};
  std::array<double, 3> y{};
};

/// X_k(a, b, c), Y_k(a, b, c) for k = 0..2. @throws InvalidArgument for a non-finite argument.
FresnelMoments generalized_fresnel(double a, double b, double c);

}  // namespace harc::walker_arbitration
