// Human model: limb capsules from the Kinect v2 layout, and the forecast's occupancy over
// time, which must contain the person at every instant between the forecast's samples.
#include "harc/manipulator_planner/human_model.hpp"

#include <harc/base/error.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mp = harc::manipulator_planner;
namespace sk = harc::skeleton;

namespace {

constexpr double kDt = 1.0 / 30;

/// A seated person: joints on a rough body outline (only the geometry matters here).
sk::Pose seated_pose() {
  sk::Pose p;
  p.row(sk::kSpineBase) << 0, 0, 0.56;
  p.row(sk::kSpineMid) << 0, 0.02, 0.80;
  p.row(sk::kSpineShoulder) << 0, 0.03, 1.02;
  p.row(sk::kNeck) << 0, 0.04, 1.08;
  p.row(sk::kHead) << 0, 0.06, 1.20;
  for (const double side : {-1.0, 1.0}) {
    const bool left = side < 0;
    p.row(left ? sk::kShoulderL : sk::kShoulderR) << 0.18 * side, 0.03, 1.00;
    p.row(left ? sk::kElbowL : sk::kElbowR) << 0.22 * side, 0.15, 0.80;
    p.row(left ? sk::kWristL : sk::kWristR) << 0.20 * side, 0.40, 0.80;
    p.row(left ? sk::kHandL : sk::kHandR) << 0.20 * side, 0.46, 0.80;
    p.row(left ? sk::kHandTipL : sk::kHandTipR) << 0.20 * side, 0.52, 0.80;
    p.row(left ? sk::kThumbL : sk::kThumbR) << 0.17 * side, 0.46, 0.81;
    p.row(left ? sk::kHipL : sk::kHipR) << 0.10 * side, 0, 0.56;
    p.row(left ? sk::kKneeL : sk::kKneeR) << 0.12 * side, 0.42, 0.55;
    p.row(left ? sk::kAnkleL : sk::kAnkleR) << 0.12 * side, 0.45, 0.10;
    p.row(left ? sk::kFootL : sk::kFootR) << 0.12 * side, 0.55, 0.05;
  }
  return p;
}

sk::TrackingStates all_tracked() {
  sk::TrackingStates t;
  t.fill(sk::Tracking::kTracked);
  return t;
}

double point_segment_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - x).norm();
}

/// Right hand reaching forward at `speed` m/s (wrist, hand, tip and thumb move together).
sk::Pose reach(const sk::Pose& start, double t, double speed) {
  sk::Pose p = start;
  for (const int j : {sk::kWristR, sk::kHandR, sk::kHandTipR, sk::kThumbR}) p(j, 1) += speed * t;
  p(sk::kElbowR, 1) += 0.5 * speed * t;
  return p;
}

mp::SkeletonForecast two_hypotheses(const sk::Pose& now) {
  mp::SkeletonForecast f;
  f.stamp = harc::Time::from_seconds(100.0);
  f.dt = kDt;
  mp::ForecastHypothesis moving{0.7, {}, {}}, still{0.3, {}, {}};
  for (int k = 0; k < 60; ++k) {
    moving.frames.push_back(reach(now, (k + 1) * kDt, 1.0));
    still.frames.push_back(now);
  }
  f.hypotheses = {moving, still};
  return f;
}

}  // namespace

TEST(HumanModel, LimbCapsulesSpanTheirJoints) {
  const sk::Pose pose = seated_pose();
  const mp::HumanModelConfig config;
  const auto caps = mp::body_capsules(pose, all_tracked(), config);
  ASSERT_EQ(caps.size(), 20u);
  ASSERT_EQ(config.limbs.size(), 20u);
  for (std::size_t i = 0; i < caps.size(); ++i) {
    const mp::Limb& l = config.limbs[i];
    EXPECT_EQ(caps[i].a, pose.row(l.joint_a).transpose()) << l.name;
    EXPECT_EQ(caps[i].b, pose.row(l.joint_b).transpose()) << l.name;
    EXPECT_EQ(caps[i].radius, l.radius) << l.name;
  }
  // Every one of the 25 joints is covered by some capsule.
  for (int j = 0; j < sk::kJoints; ++j) {
    bool covered = false;
    for (const auto& c : caps)
      covered = covered || point_segment_distance(pose.row(j).transpose(), c.a, c.b) < c.radius;
    EXPECT_TRUE(covered) << sk::joint_name(j);
  }
}

TEST(HumanModel, UntrackedJointsInflateTheirLimbsOnly) {
  sk::TrackingStates tracking = all_tracked();
  tracking[sk::kHandTipR] = sk::Tracking::kNotTracked;
  tracking[sk::kElbowL] = sk::Tracking::kInferred;  // inferred is still a measurement
  const mp::HumanModelConfig config;
  const auto caps = mp::body_capsules(seated_pose(), tracking, config, 0.01);
  for (std::size_t i = 0; i < caps.size(); ++i) {
    const mp::Limb& l = config.limbs[i];
    const bool guessed = l.joint_a == sk::kHandTipR || l.joint_b == sk::kHandTipR;
    EXPECT_DOUBLE_EQ(caps[i].radius, l.radius + 0.01 + (guessed ? 0.10 : 0.0)) << l.name;
  }
  sk::Pose bad = seated_pose();
  bad(sk::kHead, 2) = std::nan("");
  EXPECT_THROW(mp::body_capsules(bad, tracking, config), harc::InvalidArgument);
}

TEST(HumanModel, OccupancyCoversEveryIntervalOfEachHypothesis) {
  const sk::Pose now = seated_pose();
  const mp::ObservedSkeleton observed{now, all_tracked()};
  const mp::SkeletonForecast forecast = two_hypotheses(now);
  const mp::HumanModelConfig config;
  const mp::HumanOccupancy occ = mp::build_occupancy(observed, forecast, config);

  EXPECT_EQ(occ.stamp, forecast.stamp);
  EXPECT_EQ(occ.present.size(), 20u);
  ASSERT_EQ(occ.hypotheses.size(), 2u);
  EXPECT_DOUBLE_EQ(occ.hypotheses[0].probability, 0.7);
  EXPECT_DOUBLE_EQ(occ.hypotheses[1].probability, 0.3);
  EXPECT_NEAR(occ.horizon_s(), 2.0, 1e-12);
  for (const auto& h : occ.hypotheses) {
    ASSERT_EQ(h.intervals.size(), 60u);
    for (std::size_t k = 0; k < 60; ++k) {
      EXPECT_NEAR(h.intervals[k].t_begin, k * kDt, 1e-12);
      EXPECT_NEAR(h.intervals[k].t_end, (k + 1) * kDt, 1e-12);
    }
  }
  // The still hypothesis: limb radius + the default spread at the interval's later end.
  const std::size_t head = 2, hand_r = 10;
  const auto& still = occ.hypotheses[1].intervals;
  EXPECT_NEAR(still[29].capsules[head].radius, 0.12 + mp::spread_at(config, 1.0), 1e-12);
  EXPECT_NEAR(mp::spread_at(config, 1.0), 0.1238, 1e-12);
  EXPECT_NEAR(mp::spread_at(config, 0.25), 0.0423, 1e-12);
  EXPECT_NEAR(mp::spread_at(config, 5.0), 0.1616, 1e-12);
  // The moving hand sweeps 1/30 m per interval: half of it is added.
  const auto& moving = occ.hypotheses[0].intervals;
  EXPECT_NEAR(moving[29].capsules[hand_r].radius, 0.055 + mp::spread_at(config, 1.0) + 0.5 / 30,
              1e-12);

  // Containment: at any instant of an interval, every point of every limb of the linearly
  // interpolated pose, with the limb's radius and spread, lies inside that interval's capsule.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t k = rng() % 60;
    const double s = u01(rng), u = u01(rng);
    const double t = (k + s) * kDt;
    const sk::Pose at = reach(now, t, 1.0);
    const std::size_t limb = rng() % config.limbs.size();
    const mp::Limb& l = config.limbs[limb];
    const Eigen::Vector3d x =
        (1 - u) * at.row(l.joint_a).transpose() + u * at.row(l.joint_b).transpose();
    const mp::Capsule& c = moving[k].capsules[limb];
    const double needed = point_segment_distance(x, c.a, c.b) + l.radius +
                          std::max(mp::spread_at(config, k * kDt), mp::spread_at(config, t));
    EXPECT_LE(needed, c.radius + 1e-12) << "interval " << k << " limb " << l.name;
  }
}

TEST(HumanModel, PerHypothesisSpreadReplacesTheDefault) {
  const sk::Pose now = seated_pose();
  mp::SkeletonForecast f = two_hypotheses(now);
  f.hypotheses[1].spread_m.assign(60, 0.0);
  f.hypotheses[1].spread_m[9] = 0.3;
  const auto occ = mp::build_occupancy({now, all_tracked()}, f);
  const auto& still = occ.hypotheses[1].intervals;
  EXPECT_NEAR(still[8].capsules[2].radius, 0.12, 1e-12);
  EXPECT_NEAR(still[9].capsules[2].radius, 0.42, 1e-12);   // frame 9 ends interval 9
  EXPECT_NEAR(still[10].capsules[2].radius, 0.42, 1e-12);  // and starts interval 10
  EXPECT_NEAR(still[11].capsules[2].radius, 0.12, 1e-12);
}

TEST(HumanModel, IntervalsOverlappingATimeSpan) {
  const sk::Pose now = seated_pose();
  const auto occ = mp::build_occupancy({now, all_tracked()}, two_hypotheses(now));
  EXPECT_EQ(occ.intervals_overlapping(0.0, 0.0), std::make_pair(std::size_t{0}, std::size_t{1}));
  // Just inside [0.5, 0.6] s: intervals 15 to 17 (14 ends at 0.5, 18 starts at 0.6).
  const auto [first, last] = occ.intervals_overlapping(0.5 + 1e-9, 0.6 - 1e-9);
  EXPECT_EQ(first, 15u);
  EXPECT_EQ(last, 18u);
  EXPECT_EQ(occ.intervals_overlapping(2.5, 3.0).first, occ.intervals_overlapping(2.5, 3.0).second);
  EXPECT_THROW(occ.intervals_overlapping(1.0, 0.5), harc::InvalidArgument);
}

TEST(HumanModel, RejectsMalformedForecasts) {
  const sk::Pose now = seated_pose();
  const mp::ObservedSkeleton observed{now, all_tracked()};
  auto broken = [&](auto edit) {
    mp::SkeletonForecast f = two_hypotheses(now);
    edit(f);
    return f;
  };
  using F = mp::SkeletonForecast;
  const F cases[] = {
      broken([](F& f) { f.hypotheses.clear(); }),
      broken([](F& f) { f.dt = 0; }),
      broken([](F& f) { f.dt = std::nan(""); }),
      broken([](F& f) { f.hypotheses[0].probability = 0.9; }),  // sums to 1.2
      broken([](F& f) { f.hypotheses[0].probability = std::nan(""); }),
      broken([](F& f) { f.hypotheses[1].frames.pop_back(); }),
      broken([](F& f) { f.hypotheses[0].frames[30](5, 1) = INFINITY; }),
      broken([](F& f) { f.hypotheses[0].spread_m.assign(59, 0.1); }),
      broken([](F& f) { f.hypotheses[0].spread_m.assign(60, -0.1); }),
      broken([](F& f) { f.hypotheses[0].frames.resize(400, f.hypotheses[0].frames.back()); }),
  };
  for (const F& f : cases) EXPECT_THROW(mp::build_occupancy(observed, f), harc::InvalidArgument);
  mp::ObservedSkeleton nan_observed = observed;
  nan_observed.position(0, 0) = std::nan("");
  EXPECT_THROW(mp::build_occupancy(nan_observed, two_hypotheses(now)), harc::InvalidArgument);
}
