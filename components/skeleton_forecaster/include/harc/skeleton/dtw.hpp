#pragma once
// Dynamic time warping with a Sakoe-Chiba band (Sakoe & Chiba 1978), and DTW K-means with
// DTW barycentre averaging (Petitjean et al. 2011) — the thesis (§5.3.1) clusters with DTW so
// that one cluster holds one path performed at several speeds.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace harc::skeleton {

/// A time series: one frame per row (frames × features).
using Series = Eigen::MatrixXd;

struct DtwAlignment {
  double cost = 0.0;                      ///< sum of Euclidean frame distances on the path
  std::vector<std::pair<int, int>> path;  ///< (i in a, j in b), from (0,0) to (na-1, nb-1)
};

/// @param band Sakoe-Chiba radius in frames around the (scaled) diagonal; < 0: unconstrained.
///        Cell (i, j) is allowed when |i − j·(na−1)/(nb−1)| ≤ band.
///        A band too narrow to connect (0, 0) to the end gives cost +inf (and a path that
///        still runs corner to corner), never an endless walk.
/// @throws SkeletonError for empty series or different feature counts.
DtwAlignment dtw_align(const Series& a, const Series& b, int band);
/// Cost only (no path), same definition as dtw_align(a, b, band).cost.
double dtw_distance(const Series& a, const Series& b, int band);

struct DtwKMeansResult {
  std::vector<int> labels;        ///< one per series, in [0, k)
  std::vector<Series> centroids;  ///< DBA barycentres (frames of the first series' length)
  double inertia = 0.0;           ///< sum of DTW costs to the assigned centroid
  int iterations = 0;
};

/// K-means under DTW: k-means++ seeding with DTW costs, DTW assignment, DBA update.
/// @pre all series have the same number of frames and features
/// @throws SkeletonError when there are fewer series than k or the shapes differ.
DtwKMeansResult dtw_kmeans(const std::vector<Series>& series, int k, int iterations, int band,
                           std::mt19937_64& rng);

/// Sakoe-Chiba radius for two series of na and nb frames: `fraction` of the longer one
/// (rounded up, ≥ 1). The band is centred on the scaled diagonal, so a uniform speed change
/// (the generator's 0.75–1.35 × per subject) costs nothing; the radius absorbs the speed
/// changing within a gesture.
int dtw_band_for(int na, int nb, double fraction);

struct DtwKMedoidsResult {
  std::vector<int> labels;   ///< one per series, in [0, k)
  std::vector<int> medoids;  ///< index of each cluster's medoid in the input
  double inertia = 0.0;      ///< sum of normalised DTW costs to the assigned medoid
  int iterations = 0;
};

/// DTW distance normalised by the two lengths, cost / (na + nb): comparable across gestures
/// of different durations.
double dtw_normalised(const Series& a, const Series& b, double band_fraction);

/// K-medoids under dtw_normalised for series of different lengths (gestures): k-means++
/// seeding, assignment to the nearest medoid, and per cluster the member with the least total
/// distance to (at most `medoid_sample` of) its members becomes the new medoid.
/// Cost: O(iterations · n · k + k · medoid_sample²) DTWs.
/// @throws SkeletonError for fewer series than k, k < 1, or different feature counts.
DtwKMedoidsResult dtw_kmedoids(const std::vector<Series>& series, int k, int iterations,
                               double band_fraction, std::mt19937_64& rng, int medoid_sample = 60);

}  // namespace harc::skeleton
