#pragma once
// G2 clothoid splines through a list of waypoints (Bertolazzi & Frego, "Interpolating clothoid
// splines with curvature continuity", Math. Methods Appl. Sci. 41(4), 2018 — the thesis's
// [Bertolazzi and Frego, 2018]; thesis §4.3: "a G2 spline that minimises the derivative of the
// squared curvature").
//
// Points P_0 … P_{n−1}, unknown node headings θ_0 … θ_{n−1}. Segment j is the G1 fit
// (<harc/walker_arbitration/clothoid.hpp>) from (P_j, θ_j) to (P_{j+1}, θ_{j+1}), with length
// L_j, curvature κ_j at its start and sharpness κ′_j. The spline is G2 when at every interior
// node the curvature is continuous:
//   c_i(θ) = κ_{i−1} + κ′_{i−1} L_{i−1} − κ_i = 0,   i = 1 … n−2   (n−2 equations).
// An end heading may be given or free. With both given the equations are square (Newton on
// the tridiagonal Jacobian, damped). Each free end adds a degree of freedom, fixed by
//   minimise  F(θ) = Σ_j L_j κ′_j² = Σ_j ∫ κ′(s)² ds   subject to  c(θ) = 0,
// solved in the reduced space of the free end headings: for each trial the interior headings
// solve c = 0; the gradient comes from the adjoint (J_int^T λ = ∂F/∂θ_int,
// ∇F = ∂F/∂θ_ends − J_endsᵀ λ), the Hessian from differences of that gradient, and a Newton
// step with backtracking keeps every accepted iterate G2. A free end heading is kept within
// π/2 of its end chord (kFreeEndBound): Σ L κ′² falls as a path grows, and unbounded an end
// may turn backwards into an ever larger loop; where the bound holds it, the result is the
// best spline with that end on the bound. Two points: a free end makes the segment a circle
// arc (κ′ = 0), two free ends a straight line.
//
// The initial headings are the tangents of the circle through each three consecutive points
// (θ_B = φ_AB + φ_BC − φ_AC); a free end takes the tangent of its end circle.

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "harc/walker_arbitration/clothoid.hpp"
#include "harc/walker_arbitration/geometry.hpp"

namespace harc::walker_arbitration {

/// A chain of clothoids, each starting where the previous ends.
class ClothoidSpline {
 public:
  /// @throws InvalidArgument when `segments` is empty or a segment does not start within
  ///         1e-6 m and 1e-6 rad of where the previous one ends.
  explicit ClothoidSpline(std::vector<Clothoid> segments);

  const std::vector<Clothoid>& segments() const { return segments_; }
  double length() const { return offsets_.back(); }
  /// The state at arc length s along the whole chain; the heading is continuous (unwrapped).
  /// @throws InvalidArgument unless 0 ≤ s ≤ length().
  CurveState at(double s) const;
  /// States at s = 0, step, 2·step, …, and length(). @throws InvalidArgument unless step > 0
  /// and at most kMaxSamples points result.
  std::vector<CurveState> sample(double step) const;
  /// The largest |κ_end(j) − κ_start(j+1)| over the interior nodes (0 for one segment), 1/m.
  double max_curvature_jump() const;
  /// Σ_j L_j κ′_j², the objective the G2 fit minimises, 1/m³.
  double jerk() const;

 private:
  std::vector<Clothoid> segments_;
  std::vector<double> offsets_;  ///< arc length at the start of each segment, then the total
};

/// Headings the spline must take at its ends; nullopt leaves that end free.
struct SplineEnds {
  std::optional<double> start_heading;
  std::optional<double> end_heading;
};

struct G2Options {
  /// Curvature continuity wanted at each interior node, 1/m.
  double curvature_tolerance = 1e-10;
  /// Newton iterations for the interior headings, per solve.
  int max_newton_iterations = 50;
  /// Newton iterations on the free end headings (minimising Σ L κ′²).
  int max_optimisation_iterations = 50;
};

/// A free end heading stays within this of its end chord (rad).
constexpr double kFreeEndBound = M_PI / 2;

/// Points accepted by fit_g2_spline, at most.
constexpr std::size_t kMaxSplinePoints = 10'000;

struct G2Fit {
  /// G2 when `g2`; otherwise the G1 spline through the points at the headings of the best
  /// iterate (smallest curvature jump), still a continuous path with continuous heading.
  ClothoidSpline spline;
  bool g2 = false;  ///< every interior curvature jump ≤ curvature_tolerance
  double max_curvature_jump = 0.0;
  int iterations = 0;  ///< interior Newton iterations, all solves together
};

/// The G2 clothoid spline through `points` (at least two, consecutive points at least
/// kMinChord apart). Not reaching G2 is a result (`g2` false), not an exception: points that
/// double back on themselves admit no G2 clothoid spline.
/// @throws InvalidArgument for fewer than 2 or more than kMaxSplinePoints points, non-finite
///         coordinates or headings, coincident consecutive points, or bad options.
G2Fit fit_g2_spline(const std::vector<Point2>& points, const SplineEnds& ends = {},
                    const G2Options& options = {});

}  // namespace harc::walker_arbitration
