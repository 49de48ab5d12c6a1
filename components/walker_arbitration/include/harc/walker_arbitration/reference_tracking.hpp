#pragma once
// Where the walker is with respect to its reference path, and which manoeuvre people make
// there (thesis §4.5: "for the current cell j the reference (c_i^(j), θ_i^(j))").
//
// Projection: the arc length s* minimising |p − c(s)| over a window [s_hint − back,
// s_hint + ahead] of the reference (the whole curve without a hint): the nearest of samples
// every `step` metres, then Newton on the tangency condition f(s) = (p − c(s))·t(s) = 0,
// f′(s) = −1 + κ(s) (p − c(s))·n(s), kept inside the sample's bracket. The window keeps the
// projection from jumping to a far part of a path that loops back near itself; when the
// nearest sample is on an edge of the window (not an end of the curve) the walker has left
// it, and the whole curve is searched instead. Gives
// θ* = θ(s*), κ* = κ(s*) and the signed lateral deviation d = (p − c)·n (left of the path
// positive); the caller sets ω* = v κ*.
//
// Reference class, the rule: among the behaviour grid's entries of the cell holding p, the
// one whose heading is closest to θ* (|wrap(heading − θ*)| smallest, ties to the first);
// it counts only within max_heading_mismatch, since an entry of people crossing the cell the
// other way says nothing about this passage. With no such entry (an empty cell, outside the
// grid, no entry within the bound) the class is that of the reference path's own segment at
// s* (the 1.1 m from s*, pulled back to fit before the end), classified by the same
// classifier (argmax of its probabilities).

#include <array>
#include <optional>

#include "harc/walker_arbitration/clothoid_spline.hpp"
#include "harc/walker_arbitration/maneuver.hpp"

namespace harc::walker_arbitration {

struct Projection {
  CurveState state;       ///< c(s*): s, x, y, θ*, κ*
  double lateral = 0.0;   ///< d, m, left of the path positive
  double distance = 0.0;  ///< |p − c(s*)|, m
};

struct ProjectionWindow {
  double back = 0.5;   ///< m behind the hint searched
  double ahead = 2.0;  ///< m ahead of the hint
  double step = 0.05;  ///< sample spacing, m
};

/// @param s_hint the previous projection's s, or a negative value to search the whole curve.
/// @throws InvalidArgument for a non-finite p or a window step ≤ 0.
Projection project(const ClothoidSpline& curve, Point2 p, double s_hint,
                   const ProjectionWindow& window = {});

struct ReferenceClass {
  Maneuver maneuver = Maneuver::kStraight;
  double heading = 0.0;    ///< the entry's heading, or θ* when from the path
  bool from_grid = false;  ///< false: the reference path's own segment was classified
  bool valid = false;      ///< false: no grid entry and the path is shorter than a segment
};

/// The grid half of the rule: the best-matching entry of the cell holding p, nullopt when
/// there is none within max_heading_mismatch (or no grid, or p outside it).
std::optional<ReferenceClass> grid_reference_class(const BehaviourGrid* grid, Point2 p,
                                                   double theta_star,
                                                   double max_heading_mismatch = M_PI / 4);

/// The fallback half: the class of the path's own segment from s (pulled back to fit).
ReferenceClass path_reference_class(const ClothoidSpline& curve, double s,
                                    const ManeuverClassifier& classifier);

/// The rule above. `grid` may be null (no behaviour map: always the path's own segment).
ReferenceClass reference_class(const BehaviourGrid* grid, Point2 p, const ClothoidSpline& curve,
                               const Projection& projection, const ManeuverClassifier& classifier,
                               double max_heading_mismatch = M_PI / 4);

/// The index of the largest probability.
Maneuver most_likely(const std::array<double, kManeuverCount>& probabilities);

}  // namespace harc::walker_arbitration
