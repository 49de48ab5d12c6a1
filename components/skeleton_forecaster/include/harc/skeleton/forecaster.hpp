#pragma once
// The forecaster interface every method (baselines, GMM/GMR, DCT-MLP) implements, so that the
// evaluator and the component serve any of them by name.
#include <memory>
#include <string>
#include <vector>

#include "harc/skeleton/dataset.hpp"

namespace harc::skeleton {

/// A 2 s forecast: the point forecast and K ≥ 1 hypotheses with probabilities summing to 1,
/// most probable first. Positions in the frame of the input, metres; frame k is k+1 frame
/// periods after the last observed frame.
struct Forecast {
  std::vector<Pose> mean;                     ///< kHorizon poses (GMR mean for GMM/GMR)
  std::vector<std::vector<Pose>> hypotheses;  ///< K × kHorizon poses
  std::vector<double> probabilities;          ///< K, descending, sum 1
};

class Forecaster {
 public:
  virtual ~Forecaster() = default;
  virtual std::string name() const = 0;
  /// @param history kObserved consecutive complete poses (gap-filled), oldest first, 30 fps
  /// @pre every coordinate finite (check with check_history; the component does)
  virtual Forecast predict(const Pose* history) const = 0;
};

/// @throws SkeletonError naming the frame and joint of the first non-finite coordinate.
void check_history(const Pose* history);

/// Zero velocity: the last observed pose held for the whole horizon.
class ZeroVelocity final : public Forecaster {
 public:
  std::string name() const override { return "zero_velocity"; }
  Forecast predict(const Pose* history) const override;
};

/// Constant velocity: each joint continues with the velocity averaged over the last
/// `span` frame steps (span = 1 is the last difference; larger spans damp sensor noise).
class ConstantVelocity final : public Forecaster {
 public:
  explicit ConstantVelocity(int span = 3);
  std::string name() const override { return "constant_velocity"; }
  Forecast predict(const Pose* history) const override;

 private:
  int span_;
};

/// Damped, smoothed velocity: per coordinate a least-squares line through the last `span`
/// frames gives a smoothed current position p̂ and velocity v (per frame); the forecast decays
/// the velocity with time constant τ frames:  x(k) = p̂ + v·τ·(1 − e^(−k/τ)),  k = 1…60.
/// τ = 0: zero velocity from the smoothed start; τ → ∞: constant velocity from p̂.
class DampedVelocity final : public Forecaster {
 public:
  /// @throws SkeletonError for span outside [2, 12] or τ < 0 / not finite.
  DampedVelocity(int span, double tau_frames);
  std::string name() const override { return "damped_velocity"; }
  Forecast predict(const Pose* history) const override;
  int span() const { return span_; }
  double tau() const { return tau_; }

 private:
  int span_;
  double tau_;
};

}  // namespace harc::skeleton
