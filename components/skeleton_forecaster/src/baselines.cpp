#include <cmath>
#include <string>

#include "harc/skeleton/error.hpp"
#include "harc/skeleton/forecaster.hpp"

namespace harc::skeleton {

void check_history(const Pose* history) {
  for (int k = 0; k < kObserved; ++k)
    for (int j = 0; j < kJoints; ++j)
      if (!history[k].row(j).allFinite())
        throw SkeletonError("history frame " + std::to_string(k) + " joint " + joint_name(j) +
                            " is not finite");
}

namespace {
Forecast single(std::vector<Pose> poses) {
  Forecast f;
  f.hypotheses.push_back(poses);
  f.mean = std::move(poses);
  f.probabilities = {1.0};
  return f;
}
}  // namespace

Forecast ZeroVelocity::predict(const Pose* history) const {
  return single(std::vector<Pose>(kHorizon, history[kObserved - 1]));
}

ConstantVelocity::ConstantVelocity(int span) : span_(span) {
  if (span < 1 || span >= kObserved)
    throw SkeletonError("constant velocity span must be in [1, " + std::to_string(kObserved - 1) +
                        "], got " + std::to_string(span));
}

Forecast ConstantVelocity::predict(const Pose* history) const {
  const Pose& last = history[kObserved - 1];
  const Pose v = (last - history[kObserved - 1 - span_]) / span_;
  std::vector<Pose> out(kHorizon);
  for (int k = 0; k < kHorizon; ++k) out[static_cast<std::size_t>(k)] = last + (k + 1) * v;
  return single(std::move(out));
}

}  // namespace harc::skeleton
