#include "harc/skeleton/dtw.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

void check(const Series& a, const Series& b) {
  if (a.rows() == 0 || b.rows() == 0) throw SkeletonError("DTW: empty series");
  if (a.cols() != b.cols())
    throw SkeletonError("DTW: series have " + std::to_string(a.cols()) + " and " +
                        std::to_string(b.cols()) + " features");
}

bool in_band(int i, int j, int na, int nb, int band) {
  if (band < 0) return true;
  const double diag = nb > 1 ? static_cast<double>(j) * (na - 1) / (nb - 1) : 0.0;
  return std::abs(i - diag) <= band + 1e-9;
}

// Accumulated cost matrix (na × nb) with +inf outside the band.
Eigen::MatrixXd accumulate(const Series& a, const Series& b, int band) {
  const int na = static_cast<int>(a.rows()), nb = static_cast<int>(b.rows());
  Eigen::MatrixXd D = Eigen::MatrixXd::Constant(na, nb, kInf);
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) {
      if (!in_band(i, j, na, nb, band)) continue;
      const double c = (a.row(i) - b.row(j)).norm();
      double best = 0.0;
      if (i > 0 || j > 0) {
        best = kInf;
        if (i > 0) best = std::min(best, D(i - 1, j));
        if (j > 0) best = std::min(best, D(i, j - 1));
        if (i > 0 && j > 0) best = std::min(best, D(i - 1, j - 1));
      }
      D(i, j) = c + best;
    }
  return D;
}

// k-means++ draw (Arthur & Vassilvitskii 2007): index i with probability weight[i] / Σ weight,
// or a uniform `pick` when every weight is 0. Both clusterings seed through this, so a seed
// gives the same draws in either.
int draw_by_weight(const std::vector<double>& weight, std::uniform_int_distribution<int>& pick,
                   std::mt19937_64& rng) {
  double total = 0;
  for (double w : weight) total += w;
  int chosen = pick(rng);
  if (total > 0) {
    double u = std::uniform_real_distribution<double>(0.0, total)(rng);
    for (std::size_t i = 0; i < weight.size(); ++i)
      if ((u -= weight[i]) <= 0) {
        chosen = static_cast<int>(i);
        break;
      }
  }
  return chosen;
}

// Assignment step shared by both clusterings: each of the n series to the nearest of k
// centres by `distance(series, centre)`, ties to the lower centre. Writes labels and
// inertia (the sum of the chosen distances); @return whether any label changed.
template <typename Distance>
bool assign_to_nearest(int n, int k, const Distance& distance, std::vector<int>& labels,
                       double& inertia) {
  bool changed = false;
  inertia = 0;
  for (int i = 0; i < n; ++i) {
    double best = kInf;
    int nearest = 0;
    for (int c = 0; c < k; ++c) {
      const double d = distance(i, c);
      if (d < best) best = d, nearest = c;
    }
    changed |= labels[static_cast<std::size_t>(i)] != nearest;
    labels[static_cast<std::size_t>(i)] = nearest;
    inertia += best;
  }
  return changed;
}
}  // namespace

DtwAlignment dtw_align(const Series& a, const Series& b, int band) {
  check(a, b);
  const Eigen::MatrixXd D = accumulate(a, b, band);
  DtwAlignment r;
  int i = static_cast<int>(a.rows()) - 1, j = static_cast<int>(b.rows()) - 1;
  r.cost = D(i, j);
  r.path.emplace_back(i, j);
  while (i > 0 || j > 0) {
    // Every step moves toward (0, 0), the diagonal first, even when the band leaves no finite
    // neighbour (a band too narrow for the lengths: cost +inf), so the walk always ends.
    int bi = i > 0 ? i - 1 : i, bj = j > 0 ? j - 1 : j;
    double best = D(bi, bj);
    if (i > 0 && D(i - 1, j) < best) best = D(i - 1, j), bi = i - 1, bj = j;
    if (j > 0 && D(i, j - 1) < best) best = D(i, j - 1), bi = i, bj = j - 1;
    i = bi, j = bj;
    r.path.emplace_back(i, j);
  }
  std::reverse(r.path.begin(), r.path.end());
  return r;
}

double dtw_distance(const Series& a, const Series& b, int band) {
  check(a, b);
  const int na = static_cast<int>(a.rows()), nb = static_cast<int>(b.rows());
  // two rolling rows keep this allocation-light for the clustering's many calls
  std::vector<double> prev(static_cast<std::size_t>(nb), kInf),
      cur(static_cast<std::size_t>(nb), kInf);
  for (int i = 0; i < na; ++i) {
    std::fill(cur.begin(), cur.end(), kInf);
    for (int j = 0; j < nb; ++j) {
      if (!in_band(i, j, na, nb, band)) continue;
      const double c = (a.row(i) - b.row(j)).norm();
      double best = (i == 0 && j == 0) ? 0.0 : kInf;
      if (i > 0) best = std::min(best, prev[static_cast<std::size_t>(j)]);
      if (j > 0) best = std::min(best, cur[static_cast<std::size_t>(j - 1)]);
      if (i > 0 && j > 0) best = std::min(best, prev[static_cast<std::size_t>(j - 1)]);
      cur[static_cast<std::size_t>(j)] = c + best;
    }
    std::swap(prev, cur);
  }
  return prev[static_cast<std::size_t>(nb - 1)];
}

DtwKMeansResult dtw_kmeans(const std::vector<Series>& series, int k, int iterations, int band,
                           std::mt19937_64& rng) {
  const int n = static_cast<int>(series.size());
  if (k < 1 || n < k)
    throw SkeletonError("DTW K-means: " + std::to_string(n) + " series for " + std::to_string(k) +
                        " clusters");
  for (const auto& s : series)
    if (s.rows() != series[0].rows() || s.cols() != series[0].cols())
      throw SkeletonError("DTW K-means: all series must have the same shape");
  DtwKMeansResult r;
  std::uniform_int_distribution<int> pick(0, n - 1);
  r.centroids.push_back(series[static_cast<std::size_t>(pick(rng))]);
  std::vector<double> d2(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    d2[static_cast<std::size_t>(i)] =
        std::pow(dtw_distance(series[static_cast<std::size_t>(i)], r.centroids[0], band), 2);
  while (static_cast<int>(r.centroids.size()) < k) {
    r.centroids.push_back(series[static_cast<std::size_t>(draw_by_weight(d2, pick, rng))]);
    for (int i = 0; i < n; ++i)
      d2[static_cast<std::size_t>(i)] = std::min(
          d2[static_cast<std::size_t>(i)],
          std::pow(dtw_distance(series[static_cast<std::size_t>(i)], r.centroids.back(), band), 2));
  }
  r.labels.assign(static_cast<std::size_t>(n), -1);
  auto to_centroid = [&](int i, int c) {
    return dtw_distance(series[static_cast<std::size_t>(i)],
                        r.centroids[static_cast<std::size_t>(c)], band);
  };
  for (int it = 0; it < iterations; ++it) {
    const bool changed = assign_to_nearest(n, k, to_centroid, r.labels, r.inertia);
    r.iterations = it + 1;
    if (!changed) break;
    // DBA: each centroid frame becomes the mean of the member frames aligned to it
    for (int c = 0; c < k; ++c) {
      const Series& cen = r.centroids[static_cast<std::size_t>(c)];
      Series sum = Series::Zero(cen.rows(), cen.cols());
      Eigen::VectorXd cnt = Eigen::VectorXd::Zero(cen.rows());
      int members = 0;
      for (int i = 0; i < n; ++i) {
        if (r.labels[static_cast<std::size_t>(i)] != c) continue;
        ++members;
        for (const auto& [ci, si] : dtw_align(cen, series[static_cast<std::size_t>(i)], band).path)
          sum.row(ci) += series[static_cast<std::size_t>(i)].row(si), cnt(ci) += 1;
      }
      if (members == 0) {
        r.centroids[static_cast<std::size_t>(c)] = series[static_cast<std::size_t>(pick(rng))];
        continue;
      }
      for (Eigen::Index f = 0; f < cen.rows(); ++f) sum.row(f) /= cnt(f);
      r.centroids[static_cast<std::size_t>(c)] = sum;
    }
  }
  return r;
}

int dtw_band_for(int na, int nb, double fraction) {
  if (!(fraction > 0) || !std::isfinite(fraction))
    throw SkeletonError("DTW: band fraction must be > 0");
  return std::max(1, static_cast<int>(std::ceil(fraction * std::max(na, nb))));
}

double dtw_normalised(const Series& a, const Series& b, double band_fraction) {
  const int na = static_cast<int>(a.rows()), nb = static_cast<int>(b.rows());
  return dtw_distance(a, b, dtw_band_for(na, nb, band_fraction)) / (na + nb);
}

DtwKMedoidsResult dtw_kmedoids(const std::vector<Series>& series, int k, int iterations,
                               double band_fraction, std::mt19937_64& rng, int medoid_sample) {
  const int n = static_cast<int>(series.size());
  if (k < 1 || n < k)
    throw SkeletonError("DTW k-medoids: " + std::to_string(n) + " series for " + std::to_string(k) +
                        " clusters");
  for (const auto& s : series) check(s, series.front());
  auto dist = [&](int i, int j) {
    return dtw_normalised(series[static_cast<std::size_t>(i)], series[static_cast<std::size_t>(j)],
                          band_fraction);
  };
  DtwKMedoidsResult r;
  // k-means++ seeding: each next medoid drawn with probability ∝ squared distance
  std::uniform_int_distribution<int> pick(0, n - 1);
  r.medoids.push_back(pick(rng));
  std::vector<double> d2(static_cast<std::size_t>(n), kInf);
  while (static_cast<int>(r.medoids.size()) < k) {
    for (int i = 0; i < n; ++i)
      d2[static_cast<std::size_t>(i)] =
          std::min(d2[static_cast<std::size_t>(i)], std::pow(dist(i, r.medoids.back()), 2));
    r.medoids.push_back(draw_by_weight(d2, pick, rng));
  }
  r.labels.assign(static_cast<std::size_t>(n), -1);
  auto to_medoid = [&](int i, int c) { return dist(i, r.medoids[static_cast<std::size_t>(c)]); };
  auto assign = [&] { return assign_to_nearest(n, k, to_medoid, r.labels, r.inertia); };
  assign();
  for (int it = 0; it < iterations; ++it) {
    r.iterations = it + 1;
    // medoid update over a bounded sample of each cluster's members
    for (int c = 0; c < k; ++c) {
      std::vector<int> members;
      for (int i = 0; i < n; ++i)
        if (r.labels[static_cast<std::size_t>(i)] == c) members.push_back(i);
      if (members.empty()) continue;
      std::shuffle(members.begin(), members.end(), rng);
      if (static_cast<int>(members.size()) > medoid_sample)
        members.resize(static_cast<std::size_t>(medoid_sample));
      double best = kInf;
      for (int cand : members) {
        double sum = 0;
        for (int m : members) sum += m == cand ? 0.0 : dist(cand, m);
        if (sum < best) best = sum, r.medoids[static_cast<std::size_t>(c)] = cand;
      }
    }
    if (!assign()) break;
  }
  return r;
}

}  // namespace harc::skeleton
