#include "harc/skeleton/dataset.hpp"

#include <cmath>
#include <string>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {

bool GapFiller::push(const Frame& f, Pose* filled) {
  std::array<bool, kJoints> good{};
  int n_good = 0;
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  for (int j = 0; j < kJoints; ++j) {
    const auto s = f.tracking[static_cast<std::size_t>(j)];
    good[static_cast<std::size_t>(j)] = s != Tracking::kNotTracked && f.position.row(j).allFinite();
    if (good[static_cast<std::size_t>(j)]) ++n_good, centroid += f.position.row(j);
  }
  if (n_good == 0) return false;
  centroid /= n_good;
  for (int j = 0; j < kJoints; ++j)
    if (good[static_cast<std::size_t>(j)])
      last_.row(j) = f.position.row(j), have_[static_cast<std::size_t>(j)] = true;
  // never-seen joints: walk up the tree until a seen joint (or the centroid)
  for (int j = 0; j < kJoints; ++j) {
    if (have_[static_cast<std::size_t>(j)]) continue;
    int p = joint_parent(j);
    while (p >= 0 && !have_[static_cast<std::size_t>(p)]) p = joint_parent(p);
    last_.row(j) = p >= 0 ? Eigen::RowVector3d(last_.row(p)) : centroid;
  }
  any_ = true;
  *filled = last_;
  return true;
}

Dataset make_dataset(std::vector<Sequence> sequences, int stride, double min_future_valid) {
  if (stride < 1)
    throw SkeletonError("make_dataset: stride must be >= 1, got " + std::to_string(stride));
  Dataset d;
  d.sequences = std::move(sequences);
  for (std::size_t s = 0; s < d.sequences.size(); ++s) {
    const Sequence& seq = d.sequences[s];
    if (std::abs(seq.fps - 30.0) > 3.0)
      throw SkeletonError("make_dataset: sequence of subject " + seq.subject + " has fps " +
                          std::to_string(seq.fps) +
                          "; the forecaster works on 30 fps data (resample first)");
    const std::size_t n = seq.frames.size();
    std::vector<Pose> filled(n, Pose::Zero());
    std::vector<std::array<bool, kJoints>> valid(n);
    std::vector<char> person(n, 0);
    GapFiller gf;
    for (std::size_t i = 0; i < n; ++i) {
      const Frame& f = seq.frames[i];
      if (gf.push(f, &filled[i])) person[i] = 1;
      else if (i > 0) filled[i] = filled[i - 1];
      for (int j = 0; j < kJoints; ++j)
        valid[i][static_cast<std::size_t>(j)] =
            f.tracking[static_cast<std::size_t>(j)] == Tracking::kTracked &&
            f.position.row(j).allFinite();
    }
    const int total = kObserved + kHorizon;
    for (int start = 0; start + total <= static_cast<int>(n); start += stride) {
      bool ok = true;
      for (int k = 0; k < kObserved && ok; ++k) {
        const auto i = static_cast<std::size_t>(start + k);
        ok = person[i] && (k == 0 || seq.frames[i].t - seq.frames[i - 1].t < 1.5 / seq.fps);
      }
      if (!ok) continue;
      int good = 0;
      for (int k = kObserved; k < total; ++k)
        for (bool v : valid[static_cast<std::size_t>(start + k)]) good += v;
      if (good < min_future_valid * kHorizon * kJoints) continue;
      d.windows.push_back({static_cast<int>(s), start});
    }
    d.filled.push_back(std::move(filled));
    d.valid.push_back(std::move(valid));
  }
  return d;
}

}  // namespace harc::skeleton
