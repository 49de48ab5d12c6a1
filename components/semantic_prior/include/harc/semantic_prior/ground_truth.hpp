#pragma once
// Ground-truth human-motion priors from trajectories (thesis ch. 3: the training targets of
// semapp2): per map cell
//
//   time(c)      = Σ over track segments of the time spent in c           (s)
//   occupancy(c) = G_σo ∗ time (c) / Σ_c' G_σo ∗ time (c')                 sums to 1
//   stop(c)      = G_σv ∗ time_slow (c) / G_σv ∗ time (c)                   0..1
//   speed(c)     = G_σv ∗ (time · v) (c) / G_σv ∗ time (c)                  m/s
//
// where G_σ is a normalised Gaussian kernel (σ in metres, σ = 0: none), time_slow the time at
// a speed below stop_speed_mps, and v the segment speed. So the stop probability is the share
// of the agents' time in (the neighbourhood of) a cell spent nearly still — dwell counting by
// time, not by events: an agent who waits 10 s weighs ten times one who pauses 1 s — and the
// speed is the time-weighted mean. Each segment between consecutive samples is split into
// pieces of at most half a cell, its time and speed shared among them, so sparse samples
// (3 Hz) still mark every cell they cross. Segments longer than max_segment_s (a gap in a
// track) are skipped; points outside the map are ignored.
//
// The mask marks cells with data: (G_σv ∗ time)(c) ≥ min_time_s · g0, g0 the kernel's centre
// weight — a cell counts if its smoothed time is at least what min_time_s spent in that very
// cell would give. Outside the mask stop and speed are 0 (and meaningless); occupancy is
// defined everywhere.

#include <cstdint>
#include <vector>

#include "harc/semantic_prior/grid.hpp"
#include "harc/semantic_prior/trajectory.hpp"

namespace harc::semantic_prior {

struct GroundTruthConfig {
  double stop_speed_mps = 0.25;    ///< below this a segment counts as stopped
  double occupancy_sigma_m = 0.8;  ///< σo, m (two cells at 0.4 m)
  double value_sigma_m = 0.8;      ///< σv for stop and speed, m
  double min_time_s = 0.5;         ///< mask threshold (see above)
  double max_segment_s = 2.0;      ///< longer segments are gaps, skipped
};

struct GroundTruthPriors {
  FloatGrid occupancy;
  FloatGrid stop;
  FloatGrid speed;
  std::vector<std::uint8_t> mask;  ///< 1 = cell with data
  FloatGrid dwell_time;            ///< time(c), s, unsmoothed
};

/// @pre trajectories have finite points with increasing t.
/// @throws InvalidArgument for a grid out of bounds, a resolution or config value out of
///         range, a non-finite point or a time that does not increase. An empty input gives
///         a uniform occupancy and an empty mask.
GroundTruthPriors ground_truth_priors(const std::vector<Trajectory>& trajectories, int height,
                                      int width, double resolution,
                                      const GroundTruthConfig& config = {});

}  // namespace harc::semantic_prior
