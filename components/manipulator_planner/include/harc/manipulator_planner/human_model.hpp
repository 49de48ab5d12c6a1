#pragma once
// The person as capsules: one per limb between two skeleton joints of the forecaster's
// Kinect v2 25-joint layout (harc/skeleton/skeleton.hpp), for the observed skeleton now and
// for every hypothesis of a 2 s forecast (/human/skeleton_forecast: K hypotheses with
// probabilities, frame k at (k + 1)·dt after the last observed frame).
//
// Occupancy over time: interval k = [k·dt, (k+1)·dt] (s after the forecast's stamp) lies
// between pose P_{k−1} (P_{−1} = the observed pose) and P_k. Its capsule for a limb a–b is
// the one between the two poses' midpoints, with radius
//     limb radius + max(spread_{k−1}, spread_k) + max(|Δa|, |Δb|) / 2,
// which contains the limb at every instant of the interval when the joints move linearly
// between the samples: a point (1−u)·a(s) + u·b(s) of the limb is at most
// ½·max(|Δa|, |Δb|) from its position at the interval's middle. `spread` is the forecast's
// own uncertainty at that frame (metres, per hypothesis when the caller has it; otherwise
// HumanModelConfig::spread_by_time).
#include "harc/manipulator_planner/geometry.hpp"

#include <harc/base/time.hpp>
#include <harc/skeleton/skeleton.hpp>

#include <utility>
#include <vector>

namespace harc::manipulator_planner {

/// A limb: the capsule between two joints.
struct Limb {
  const char* name;
  int joint_a, joint_b;
  double radius;  ///< m
};

/// The 20 limbs of the Kinect v2 layout (torso, neck, head, shoulders, upper arms, forearms,
/// hands, thumbs, pelvis, thighs, shanks, feet); radii in docs/manipulator_planner.md.
const std::vector<Limb>& kinect_v2_limbs();

struct HumanModelConfig {
  std::vector<Limb> limbs = kinect_v2_limbs();
  /// Added to the limbs of a joint the sensor did not track (its position is a guess).
  double untracked_inflation_m = 0.10;
  /// Forecast error (m) by time after the last observation (s), piecewise linear, held
  /// beyond the last point. Default: twice the GMM/GMR forecaster's MPJPE at 0.5, 1 and 2 s
  /// on held-out subjects (docs/skeleton_forecaster.md: 42.3, 61.9, 80.8 mm; its p95 over
  /// windows is twice its mean).
  std::vector<std::pair<double, double>> spread_by_time{
      {0.0, 0.0}, {0.5, 0.0846}, {1.0, 0.1238}, {2.0, 0.1616}};
};

struct ObservedSkeleton {
  skeleton::Pose position = skeleton::Pose::Zero();  ///< m, world frame
  skeleton::TrackingStates tracking{};
};

struct ForecastHypothesis {
  double probability = 0.0;
  std::vector<skeleton::Pose> frames;  ///< m, world frame; frame k at (k+1)·dt
  /// Per frame (same length as frames) or empty: use HumanModelConfig::spread_by_time.
  std::vector<double> spread_m;
};

struct SkeletonForecast {
  Time stamp;       ///< of the last observed frame
  double dt = 0.0;  ///< s between frames
  std::vector<ForecastHypothesis> hypotheses;
};

/// The occupancy of one time interval, seconds after HumanOccupancy::stamp.
struct OccupancyInterval {
  double t_begin = 0.0, t_end = 0.0;
  std::vector<Capsule> capsules;  ///< one per limb, in HumanModelConfig::limbs order
};

struct HypothesisOccupancy {
  double probability = 0.0;
  std::vector<OccupancyInterval> intervals;  ///< consecutive, from 0 to the horizon
};

struct HumanOccupancy {
  Time stamp;
  std::vector<Capsule> present;  ///< the observed skeleton
  std::vector<HypothesisOccupancy> hypotheses;
  /// Seconds after `stamp` up to which the hypotheses say where the person is.
  double horizon_s() const;
  /// Indices [first, last) of the intervals that overlap [t0, t1] (s after stamp); empty
  /// when the span lies beyond the horizon. Every hypothesis has the same intervals.
  std::pair<std::size_t, std::size_t> intervals_overlapping(double t0, double t1) const;
};

/// Capsules of one pose: each limb with its radius, plus `inflation_m`, plus
/// untracked_inflation_m where either joint is not tracked.
/// @throws InvalidArgument for a non-finite coordinate or a negative inflation
std::vector<Capsule> body_capsules(const skeleton::Pose& pose,
                                   const skeleton::TrackingStates& tracking,
                                   const HumanModelConfig& config, double inflation_m = 0.0);

/// The forecast error of config.spread_by_time at `t` s after the observation.
double spread_at(const HumanModelConfig& config, double t);

/// @throws InvalidArgument naming the bad value: no hypotheses, dt not in (0, 1] s, more
///         than 10 s of frames, hypotheses of different lengths or with no frame,
///         probabilities outside [0, 1] or not summing to 1 (±1e-3), non-finite
///         coordinates, spreads of the wrong length or outside [0, 5] m
HumanOccupancy build_occupancy(const ObservedSkeleton& observed, const SkeletonForecast& forecast,
                               const HumanModelConfig& config = {});

}  // namespace harc::manipulator_planner
