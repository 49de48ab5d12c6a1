#pragma once
// The confidence ε of the user's current manoeuvre (thesis §4.5, Eq. 4.7: λ = 1 − ε), as the
// controller computes it by default (docs/walker_arbitration.md, "Compliance: ε from the
// neighbourhood, filtered, τ_β gated").
//
// The thesis takes ε = p(c*), the softmax probability of the one reference class c* of the
// cell. Net2 is near-certain on most segments, so that ε jumps between 0 and 1 whenever the
// user's normal manoeuvre is not the reference's (a lane change, a corner cut on the other
// side of a crossing), and λ follows. The behavioural map stores every (class, heading)
// passage people made through a cell; a manoeuvre is "normal" when people made it there, in
// the direction the user is walking. So:
//   N = { c : an entry (c, θ_e) of the cell holding p or of its (2r+1)² − 1 neighbours has
//             |wrap(θ_e − θ)| ≤ max_heading_mismatch },   θ the user's heading,
//   ε = Σ_{c ∈ N} p(c)                                  (the probability the motion is normal),
// with N = ∅ (entries nearby, none in this direction) giving ε = 0: nobody walks this way
// here. No grid, p outside it, or no entry at all in the neighbourhood: no answer (nullopt),
// and the caller falls back to the thesis's p(c*).
//
// The filter: ε_f ← ε_f + (1 − e^(−Δt/T)) (ε − ε_f), a first-order low-pass with time
// constant T (time passed in). A one-segment blip of the classifier then moves λ by
// 1 − e^(−Δt/T), not by 1; a sustained departure still takes λ to 1 within a few T.

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "harc/walker_arbitration/maneuver.hpp"

namespace harc::walker_arbitration {

struct NeighbourhoodConfig {
  int radius_cells = 1;                    ///< r: the 3 × 3 cells around the walker's
  double max_heading_mismatch = M_PI / 4;  ///< rad, entries' heading vs the user's
};

/// Which manoeuvres people make near p heading like `heading` (N above, by Maneuver index).
/// nullopt: no grid, p outside it, or no entries in the neighbourhood.
/// @throws InvalidArgument for radius_cells outside [0, 8] or a negative mismatch bound.
std::optional<std::array<bool, kManeuverCount>> normal_maneuvers(const BehaviourGrid* grid,
                                                                 Point2 p, double heading,
                                                                 const NeighbourhoodConfig& config);

/// normal_maneuvers for one grid and config at O(log n) per query, what the controller calls
/// every step: per cell, the headings of every entry of its neighbourhood, sorted per class
/// (built once; the department floor's busiest cells hold 433 entries, 3 × 3 of them would be
/// ~3900 comparisons a step). The nearest heading on the circle is a sorted neighbour of θ or
/// one of the two ends. Gives exactly what normal_maneuvers gives (tested on random grids).
class NeighbourhoodIndex {
 public:
  /// @throws InvalidArgument as normal_maneuvers does for a bad config.
  NeighbourhoodIndex(const BehaviourGrid& grid, const NeighbourhoodConfig& config);
  std::optional<std::array<bool, kManeuverCount>> normal_maneuvers(Point2 p, double heading) const;

 private:
  struct Cell {
    bool any = false;  ///< any entry in the neighbourhood at all
    std::array<std::vector<double>, kManeuverCount> headings;  ///< wrapped, sorted
  };
  Point2 origin_;
  double cell_size_ = 1.0;
  int width_ = 0, height_ = 0;
  double max_mismatch_ = 0.0;
  std::vector<Cell> cells_;
};

/// ε = Σ_{c ∈ N} p(c), clamped into [0, 1]; 0 for an empty N or non-finite probabilities.
double normal_confidence(const std::array<bool, kManeuverCount>& normal,
                         const std::array<double, kManeuverCount>& probabilities);

/// The low-pass on ε above. T = 0 passes ε through.
class ConfidenceFilter {
 public:
  /// @throws InvalidArgument for a negative or non-finite time constant.
  explicit ConfidenceFilter(double time_constant_s, double initial = 1.0);
  /// One step of Δt seconds towards `epsilon`; returns ε_f. A non-finite ε or Δt ≤ 0 leaves
  /// ε_f as it is (a repeated stamp moves nothing).
  double update(double epsilon, double dt);
  double value() const { return value_; }
  void reset(double value = 1.0);

 private:
  double time_constant_s_;
  double value_;
};

}  // namespace harc::walker_arbitration
