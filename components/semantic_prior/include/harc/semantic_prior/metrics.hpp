#pragma once
// The evaluation metrics of thesis ch. 3 (Table 3.7) between a ground-truth prior P and a
// prediction Q over the same grid. Both are first made distributions: negative values
// clamped to 0 (a regression output may dip below), each divided by its sum over the cells
// considered (the mask, or every cell), so a stop or speed layer is compared by its shape as
// the occupancy is.
//
//   KL(P‖Q)  = Σ_c P̂(c) log(P̂(c) / Q̂(c)),   P̂ = (P/ΣP + ε) / (1 + nε), Q̂ likewise
//   rKL      = KL(Q‖P)
//
// ε = kKlEpsilon = 1e-6 (n cells considered): the mass of a cell nobody visited in a 256²
// map is ~1.5e-5 on average, so ε keeps log finite without flattening the maps. A map that
// sums to 0 is uniform.
//
//   EMD(P, Q) = Wasserstein-1 distance with the Euclidean ground distance, in metres
//
// computed by OpenCV's cv::EMD (Rubner et al. 2000) on signatures [weight, x, y] of the maps
// summed over blocks of f × f cells (f the smallest factor that leaves at most
// max_bins_side bins a side; bins of zero mass dropped), bin positions the blocks' centres in
// cells, the result times the cell size. f = 1 keeps every cell.

#include <cstdint>
#include <string>
#include <vector>

#include "harc/semantic_prior/grid.hpp"

namespace harc::semantic_prior {

constexpr double kKlEpsilon = 1e-6;

/// @param mask empty (all cells) or one entry per cell, non-zero = considered.
/// @throws InvalidArgument for grids of different sizes, a wrong mask size, an empty mask,
///         NaN values or epsilon ≤ 0.
double kl_divergence(const FloatGrid& p, const FloatGrid& q,
                     const std::vector<std::uint8_t>& mask = {}, double epsilon = kKlEpsilon);
/// KL(Q‖P), the same normalisation.
double reverse_kl_divergence(const FloatGrid& p, const FloatGrid& q,
                             const std::vector<std::uint8_t>& mask = {},
                             double epsilon = kKlEpsilon);

struct EmdOptions {
  /// 1..256. cv::EMD's cost grows fast with the bin count: on a 256² map, measured
  /// (docs/semantic_prior.md) 32 ms CPU at 16 bins a side, 0.41 s at 24, 1.4 s at 32, 6 s at
  /// 48, while the distance moved by < 6% between 24 and 48 bins.
  int max_bins_side = 24;
};

/// EMD in metres; `resolution` m per cell. Cells outside the mask are left out.
/// @throws InvalidArgument as kl_divergence, for resolution ≤ 0 or options out of range.
double emd_metres(const FloatGrid& p, const FloatGrid& q, double resolution,
                  const std::vector<std::uint8_t>& mask = {}, const EmdOptions& options = {});

/// The three metrics of one scene and prior layer.
struct PriorMetrics {
  double kl = 0.0;
  double reverse_kl = 0.0;
  double emd_m = 0.0;
};
PriorMetrics evaluate_prior(const FloatGrid& ground_truth, const FloatGrid& prediction,
                            double resolution, const std::vector<std::uint8_t>& mask = {},
                            const EmdOptions& options = {});

}  // namespace harc::semantic_prior
