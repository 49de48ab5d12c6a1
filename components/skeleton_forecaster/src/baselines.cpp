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

DampedVelocity::DampedVelocity(int span, double tau) : span_(span), tau_(tau) {
  if (span < 2 || span > kObserved)
    throw SkeletonError("damped velocity span must be in [2, " + std::to_string(kObserved) +
                        "], got " + std::to_string(span));
  if (!(tau >= 0) || !std::isfinite(tau))
    throw SkeletonError("damped velocity tau must be finite and >= 0, got " + std::to_string(tau));
}

Forecast DampedVelocity::predict(const Pose* history) const {
  // least squares on u = k − ū over the last span frames: v = Σ u·x / Σ u², p̂ = x̄ + v·u_last
  const int n = span_;
  const double u_mean = 0.5 * (n - 1);
  Pose mean = Pose::Zero(), num = Pose::Zero();
  double den = 0;
  for (int k = 0; k < n; ++k) {
    const Pose& x = history[kObserved - n + k];
    const double u = k - u_mean;
    mean += x;
    num += u * x;
    den += u * u;
  }
  mean /= n;
  const Pose v = num / den;
  const Pose start = mean + u_mean * v;
  std::vector<Pose> out(kHorizon);
  for (int k = 0; k < kHorizon; ++k) {
    const double gain = tau_ > 0 ? tau_ * (1.0 - std::exp(-(k + 1) / tau_)) : 0.0;
    out[static_cast<std::size_t>(k)] = start + gain * v;
  }
  return single(std::move(out));
}

}  // namespace harc::skeleton
