#include "harc/manipulator_planner/human_model.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>

namespace harc::manipulator_planner {
namespace {

namespace sk = harc::skeleton;

constexpr double kMaxDt = 1.0;        // s; the forecaster publishes 1/30 s
constexpr double kMaxHorizon = 10.0;  // s; the forecaster publishes 2 s
constexpr double kMaxSpread = 5.0;    // m; more is no forecast at all

void check_limbs(const HumanModelConfig& c) {
  for (const Limb& l : c.limbs)
    HARC_THROW_UNLESS(l.joint_a >= 0 && l.joint_a < sk::kJoints && l.joint_b >= 0 &&
                          l.joint_b < sk::kJoints && std::isfinite(l.radius) && l.radius >= 0,
                      l.name, l.joint_a, l.joint_b, l.radius);
  HARC_THROW_UNLESS(std::isfinite(c.untracked_inflation_m) && c.untracked_inflation_m >= 0,
                    c.untracked_inflation_m);
}

Eigen::Vector3d joint(const sk::Pose& p, int j) { return p.row(j).transpose(); }

}  // namespace

const std::vector<Limb>& kinect_v2_limbs() {
  // Radii: half the adult body widths at that limb, rounded up (docs/manipulator_planner.md).
  static const std::vector<Limb> limbs{
      {"torso", sk::kSpineBase, sk::kSpineShoulder, 0.17},
      {"neck", sk::kSpineShoulder, sk::kNeck, 0.07},
      {"head", sk::kNeck, sk::kHead, 0.12},
      {"shoulder_l", sk::kSpineShoulder, sk::kShoulderL, 0.07},
      {"shoulder_r", sk::kSpineShoulder, sk::kShoulderR, 0.07},
      {"upper_arm_l", sk::kShoulderL, sk::kElbowL, 0.06},
      {"upper_arm_r", sk::kShoulderR, sk::kElbowR, 0.06},
      {"forearm_l", sk::kElbowL, sk::kWristL, 0.05},
      {"forearm_r", sk::kElbowR, sk::kWristR, 0.05},
      {"hand_l", sk::kWristL, sk::kHandTipL, 0.055},
      {"hand_r", sk::kWristR, sk::kHandTipR, 0.055},
      {"thumb_l", sk::kHandL, sk::kThumbL, 0.03},
      {"thumb_r", sk::kHandR, sk::kThumbR, 0.03},
      {"pelvis", sk::kHipL, sk::kHipR, 0.10},
      {"thigh_l", sk::kHipL, sk::kKneeL, 0.09},
      {"thigh_r", sk::kHipR, sk::kKneeR, 0.09},
      {"shank_l", sk::kKneeL, sk::kAnkleL, 0.065},
      {"shank_r", sk::kKneeR, sk::kAnkleR, 0.065},
      {"foot_l", sk::kAnkleL, sk::kFootL, 0.055},
      {"foot_r", sk::kAnkleR, sk::kFootR, 0.055},
  };
  return limbs;
}

double HumanOccupancy::horizon_s() const {
  if (hypotheses.empty() || hypotheses.front().intervals.empty()) return 0.0;
  return hypotheses.front().intervals.back().t_end;
}

std::pair<std::size_t, std::size_t> HumanOccupancy::intervals_overlapping(double t0,
                                                                          double t1) const {
  HARC_THROW_UNLESS(std::isfinite(t0) && std::isfinite(t1) && t0 <= t1, t0, t1);
  if (hypotheses.empty()) return {0, 0};
  const auto& iv = hypotheses.front().intervals;
  std::size_t first = 0;
  while (first < iv.size() && iv[first].t_end < t0) ++first;
  std::size_t last = first;
  while (last < iv.size() && iv[last].t_begin <= t1) ++last;
  return {first, last};
}

std::vector<Capsule> body_capsules(const sk::Pose& pose, const sk::TrackingStates& tracking,
                                   const HumanModelConfig& config, double inflation_m) {
  check_limbs(config);
  HARC_THROW_UNLESS(sk::all_finite(pose), "skeleton pose must be finite");
  HARC_THROW_UNLESS(std::isfinite(inflation_m) && inflation_m >= 0, inflation_m);
  std::vector<Capsule> out;
  out.reserve(config.limbs.size());
  for (const Limb& l : config.limbs) {
    const bool guessed =
        tracking[static_cast<std::size_t>(l.joint_a)] == sk::Tracking::kNotTracked ||
        tracking[static_cast<std::size_t>(l.joint_b)] == sk::Tracking::kNotTracked;
    out.push_back({joint(pose, l.joint_a), joint(pose, l.joint_b),
                   l.radius + inflation_m + (guessed ? config.untracked_inflation_m : 0.0)});
  }
  return out;
}

double spread_at(const HumanModelConfig& config, double t) {
  const auto& pts = config.spread_by_time;
  HARC_THROW_UNLESS(!pts.empty(), "spread_by_time needs at least one point");
  if (t <= pts.front().first) return pts.front().second;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (t <= pts[i].first) {
      const auto& [t0, s0] = pts[i - 1];
      const auto& [t1, s1] = pts[i];
      return t1 > t0 ? s0 + (s1 - s0) * (t - t0) / (t1 - t0) : s1;
    }
  }
  return pts.back().second;
}

HumanOccupancy build_occupancy(const ObservedSkeleton& observed, const SkeletonForecast& forecast,
                               const HumanModelConfig& config) {
  check_limbs(config);
  for (std::size_t i = 0; i < config.spread_by_time.size(); ++i) {
    const auto& [t, s] = config.spread_by_time[i];
    HARC_THROW_UNLESS(std::isfinite(t) && std::isfinite(s) && s >= 0 &&
                          (i == 0 || t >= config.spread_by_time[i - 1].first),
                      i, t, s);
  }
  const auto& hyps = forecast.hypotheses;
  HARC_THROW_UNLESS(!hyps.empty(), "a forecast needs at least one hypothesis");
  HARC_THROW_UNLESS(std::isfinite(forecast.dt) && forecast.dt > 0 && forecast.dt <= kMaxDt,
                    forecast.dt);
  const std::size_t frames = hyps.front().frames.size();
  HARC_THROW_UNLESS(frames > 0, frames);
  HARC_THROW_UNLESS(static_cast<double>(frames) * forecast.dt <= kMaxHorizon, frames, forecast.dt);
  double total = 0;
  for (std::size_t k = 0; k < hyps.size(); ++k) {
    const ForecastHypothesis& h = hyps[k];
    HARC_THROW_UNLESS(std::isfinite(h.probability) && h.probability >= 0 && h.probability <= 1, k,
                      h.probability);
    HARC_THROW_UNLESS(h.frames.size() == frames, k, h.frames.size(), frames);
    HARC_THROW_UNLESS(h.spread_m.empty() || h.spread_m.size() == frames, k, h.spread_m.size(),
                      frames);
    for (std::size_t f = 0; f < frames; ++f)
      HARC_THROW_UNLESS(sk::all_finite(h.frames[f]), "forecast pose must be finite", k, f);
    for (std::size_t f = 0; f < h.spread_m.size(); ++f)
      HARC_THROW_UNLESS(
          std::isfinite(h.spread_m[f]) && h.spread_m[f] >= 0 && h.spread_m[f] <= kMaxSpread, k, f,
          h.spread_m[f]);
    total += h.probability;
  }
  HARC_THROW_UNLESS(std::abs(total - 1.0) <= 1e-3, "probabilities must sum to 1", total);

  HumanOccupancy occ;
  occ.stamp = forecast.stamp;
  occ.present = body_capsules(observed.position, observed.tracking, config);
  occ.hypotheses.reserve(hyps.size());
  for (const ForecastHypothesis& h : hyps) {
    HypothesisOccupancy out;
    out.probability = h.probability;
    out.intervals.reserve(frames);
    auto spread = [&](std::size_t f) {
      return h.spread_m.empty() ? spread_at(config, static_cast<double>(f + 1) * forecast.dt)
                                : h.spread_m[f];
    };
    for (std::size_t f = 0; f < frames; ++f) {
      const sk::Pose& from = f == 0 ? observed.position : h.frames[f - 1];
      const sk::Pose& to = h.frames[f];
      const double spread_here = std::max(f == 0 ? 0.0 : spread(f - 1), spread(f));
      OccupancyInterval iv;
      iv.t_begin = static_cast<double>(f) * forecast.dt;
      iv.t_end = static_cast<double>(f + 1) * forecast.dt;
      iv.capsules.reserve(config.limbs.size());
      for (const Limb& l : config.limbs) {
        const Eigen::Vector3d a0 = joint(from, l.joint_a), a1 = joint(to, l.joint_a);
        const Eigen::Vector3d b0 = joint(from, l.joint_b), b1 = joint(to, l.joint_b);
        const double sweep = std::max((a1 - a0).norm(), (b1 - b0).norm()) / 2;
        iv.capsules.push_back({(a0 + a1) / 2, (b0 + b1) / 2, l.radius + spread_here + sweep});
      }
      out.intervals.push_back(std::move(iv));
    }
    occ.hypotheses.push_back(std::move(out));
  }
  return occ;
}

}  // namespace harc::manipulator_planner
