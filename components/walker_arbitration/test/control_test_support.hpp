#pragma once
// Shared by the control core's tests and benchmark: a fake classifier (the real Net1 + Net2
// come from the offline branch) and a kinematic walker that turns (v, α) into encoder counts.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "harc/walker_arbitration/maneuver.hpp"
#include "harc/walker_arbitration/odometry.hpp"

namespace harc::walker_arbitration::testing {

/// Fixed probabilities when set; otherwise a rule on the segment's heading change (sum of
/// the κ channel × δs): > 0.3 rad left, < −0.3 rad right, else straight, at 0.8 / 0.1 / 0.1.
class FakeClassifier final : public ManeuverClassifier {
 public:
  std::optional<std::array<double, kManeuverCount>> fixed;
  mutable int calls = 0;

  std::array<double, kManeuverCount> classify(const SegmentFeatures& f) const override {
    ++calls;
    if (fixed) return *fixed;
    double turn = 0.0;
    for (int i = 0; i < kSegmentSamples - 1; ++i)
      turn += f[static_cast<std::size_t>(4 * kSegmentSamples + i)] * kSegmentStep;
    if (turn > 0.3) return {0.8, 0.1, 0.1};
    if (turn < -0.3) return {0.1, 0.8, 0.1};
    return {0.1, 0.1, 0.8};
  }
};

/// The walker as the simulator moves it (bicycle model on the mean caster tan, rear wheels
/// on the yaw rate), integrated in fine sub-steps; counts rounded as the encoders report.
struct KinematicWalker {
  WalkerGeometry g;
  Pose2 pose;
  std::array<double, 2> counts{0.0, 0.0};
  std::array<double, 2> alpha{0.0, 0.0};

  void advance(double v, double dt, int substeps = 10) {
    const double h = dt / substeps;
    for (int k = 0; k < substeps; ++k) {
      const double omega = v * (std::tan(alpha[0]) + std::tan(alpha[1])) / (2.0 * g.wheelbase);
      const double mid = pose.theta + 0.5 * omega * h;
      pose.x += v * h * std::cos(mid);
      pose.y += v * h * std::sin(mid);
      pose.theta += omega * h;
      const double wheel[2] = {v + omega * g.rear_track / 2.0, v - omega * g.rear_track / 2.0};
      for (int i = 0; i < 2; ++i)
        counts[static_cast<std::size_t>(i)] +=
            wheel[i] * h / (2.0 * M_PI * g.wheel_radius) * g.encoder_counts_per_rev;
    }
  }
  WheelReading reading() const {
    return {{std::llround(counts[0]), std::llround(counts[1])}, alpha};
  }
};

}  // namespace harc::walker_arbitration::testing
