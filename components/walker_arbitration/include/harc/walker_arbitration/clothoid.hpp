#pragma once
// Clothoid arcs and G1 Hermite fitting (Bertolazzi & Frego, "Fast and accurate clothoid
// fitting", Math. Methods Appl. Sci. 38(5), 2015, arXiv:1209.0910).
//
// A clothoid is the curve whose curvature grows linearly with arc length (thesis §4.3):
//   θ(s) = θ0 + κ0 s + κ′ s²/2,   κ(s) = κ0 + κ′ s,
//   x(s) = x0 + ∫₀ˢ cos θ(τ) dτ = x0 + s X_0(κ′s², κ0 s, θ0),   y(s) = y0 + s Y_0(…)
// with the generalised Fresnel integrals X_k, Y_k of <harc/walker_arbitration/fresnel.hpp>.
//
// G1 fit (the paper's §2): given (x0, y0, θ0) and (x1, y1, θ1), with r = |Δp|,
// φ = atan2(Δy, Δx), φ0 = θ0 − φ and φ1 = θ1 − φ wrapped into (−π, π], δ = φ1 − φ0, the
// three equations in (L, κ0, κ′) reduce to one in A = κ′L²/2:
//   g(A) = Y_0(2A, δ − A, φ0) = 0,   g′(A) = X_2(2A, δ − A, φ0) − X_1(2A, δ − A, φ0),
// solved by Newton from the paper's guess
//   A ≈ (φ0 + φ1)(c0 + c1 φ̂0φ̂1 + c2 (φ̂0φ̂1)² + (c3 + c4 φ̂0φ̂1)(φ̂0² + φ̂1²) + c5 (φ̂0⁴ + φ̂1⁴)),
//   φ̂ = φ/π (its refinement of A ≈ 3(φ0 + φ1)); then
//   L = r / X_0(2A, δ − A, φ0),   κ0 = (δ − A)/L,   κ′ = 2A/L².
// The end heading is θ0 + δ: θ1 up to a multiple of 2π, exactly.

#include <cstddef>
#include <vector>

#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

/// A point of a curve at arc length s.
struct CurveState {
  double s = 0.0;
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  ///< heading, continuous along the curve (not wrapped)
  double kappa = 0.0;  ///< curvature, 1/m, positive turning left
};

/// Points closer than this (m) are coincident: no heading joins them.
constexpr double kMinChord = 1e-9;
/// sample() returns at most this many points; a finer step is a caller error.
constexpr std::size_t kMaxSamples = 1'000'000;

class Clothoid {
 public:
  /// @throws InvalidArgument for a non-finite value or a negative length.
  Clothoid(Pose2 start, double kappa, double dkappa, double length);

  const Pose2& start() const { return start_; }
  double kappa() const { return kappa_; }    ///< κ0, curvature at s = 0
  double dkappa() const { return dkappa_; }  ///< κ′, curvature change per metre
  double length() const { return length_; }
  double kappa_end() const { return kappa_ + dkappa_ * length_; }
  double theta_end() const { return start_.theta + (kappa_ + 0.5 * dkappa_ * length_) * length_; }

  /// The state at arc length s. @throws InvalidArgument unless 0 ≤ s ≤ length().
  CurveState at(double s) const;
  CurveState end() const { return at(length_); }
  /// States at s = 0, step, 2·step, …, and at length() (always the last one).
  /// @throws InvalidArgument unless step > 0 and at most kMaxSamples points result.
  std::vector<CurveState> sample(double step) const;

 private:
  Pose2 start_;
  double kappa_;
  double dkappa_;
  double length_;
};

/// How the fitted (L, κ0, κ′) move with the end headings: derivatives by θ0 ([0]) and θ1
/// ([1]) at fixed end points, by implicit differentiation of g(A) = 0. The G2 spline's Newton
/// steps are built from these.
struct G1Sensitivity {
  double length[2] = {0.0, 0.0};
  double kappa[2] = {0.0, 0.0};
  double dkappa[2] = {0.0, 0.0};
};

struct G1Fit {
  Clothoid curve;
  G1Sensitivity sensitivity;
  int iterations = 0;  ///< Newton iterations spent
};

/// The clothoid from `start` to `end` with the given headings (the paper's unique solution
/// with |φ0|, |φ1| ≤ π).
/// @throws InvalidArgument for a non-finite value or points closer than kMinChord;
///         harc::Error if Newton fails to converge (never seen over the tested domain).
G1Fit fit_g1(const Pose2& start, const Pose2& end);

}  // namespace harc::walker_arbitration
