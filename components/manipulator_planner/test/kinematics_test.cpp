// UR5e kinematics: forward against ur_sim's arm and UR's zero pose, inverse round trips,
// singular and unreachable poses, solution selection within limits.
#include "harc/manipulator_planner/arm_model.hpp"
#include "harc/manipulator_planner/ur5e_kinematics.hpp"

#include <harc/base/error.hpp>
#include <harc/ur_sim/ur5e_arm.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mp = harc::manipulator_planner;

namespace {

constexpr double kPi = 3.141592653589793;

mp::Joints random_joints(std::mt19937_64& rng, double range = kPi) {
  std::uniform_real_distribution<double> u(-range, range);
  mp::Joints q{};
  for (double& v : q) v = u(rng);
  return q;
}

double max_abs_diff(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

double angle_diff(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

bool same_joints_mod_2pi(const mp::Joints& a, const mp::Joints& b, double tol) {
  for (std::size_t j = 0; j < 6; ++j)
    if (angle_diff(a[j], b[j]) > tol) return false;
  return true;
}

mp::JointLimits full_limits() {
  mp::JointLimits l;
  for (std::size_t j = 0; j < 6; ++j) {
    l.min_position[j] = -2 * kPi;
    l.max_position[j] = 2 * kPi;
    l.max_speed[j] = kPi;
    l.max_acceleration[j] = 1.4;
  }
  return l;
}

}  // namespace

TEST(Ur5eKinematics, ZeroPoseIsUrsStretchedArm) {
  // q = 0: the arm stretched along the base's x axis; flange at (a2 + a3, −(d4 + d6), d1 − d5)
  // pointing along −y (UR5e DH table).
  const Eigen::Isometry3d t = mp::forward_kinematics({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(t.translation().x(), -0.425 - 0.3922, 1e-12);
  EXPECT_NEAR(t.translation().y(), -(0.1333 + 0.0996), 1e-12);
  EXPECT_NEAR(t.translation().z(), 0.1625 - 0.0997, 1e-12);
  EXPECT_NEAR(t.linear().col(2).y(), -1.0, 1e-12);
}

TEST(Ur5eKinematics, ForwardAgreesWithUrSimArm) {
  std::mt19937_64 rng(15);
  for (int i = 0; i < 2000; ++i) {
    const mp::Joints q = random_joints(rng, 2 * kPi);
    const Eigen::Isometry3d ours = mp::forward_kinematics(q);
    const auto sim = harc::ur_sim::Ur5eArm::forward_kinematics(q);
    const Eigen::Vector3d rv(sim[3], sim[4], sim[5]);
    // ur_sim reports a rotation vector; its axis-from-diagonal branch near π is approximate,
    // so those (rare) samples compare positions only.
    const double angle = rv.norm();
    EXPECT_NEAR(ours.translation().x(), sim[0], 1e-12) << i;
    EXPECT_NEAR(ours.translation().y(), sim[1], 1e-12) << i;
    EXPECT_NEAR(ours.translation().z(), sim[2], 1e-12) << i;
    if (angle < kPi - 1e-3) {
      const Eigen::Matrix3d r = angle > 0 ? Eigen::AngleAxisd(angle, rv / angle).toRotationMatrix()
                                          : Eigen::Matrix3d::Identity();
      EXPECT_LT((r - ours.linear()).cwiseAbs().maxCoeff(), 1e-9) << i;
    }
  }
}

TEST(Ur5eKinematics, InverseRoundTripsRandomPoses) {
  std::mt19937_64 rng(7);
  int regular = 0;
  for (int i = 0; i < 2000; ++i) {
    const mp::Joints q = random_joints(rng);
    const Eigen::Isometry3d target = mp::forward_kinematics(q);
    const mp::IkResult ik = mp::inverse_kinematics(target, q);
    ASSERT_NE(ik.status, mp::IkStatus::kUnreachable) << i;
    if (ik.status == mp::IkStatus::kOk) ++regular;
    // Branches come in pairs (elbow up/down); poses near the edge of the workspace lose some.
    EXPECT_LE(ik.solutions.size(), 8u) << i;
    EXPECT_EQ(ik.solutions.size() % 2, 0u) << i;
    bool found_original = false;
    for (const mp::Joints& s : ik.solutions) {
      for (double v : s) {
        ASSERT_TRUE(std::isfinite(v));
        EXPECT_GT(v, -kPi - 1e-12);
        EXPECT_LE(v, kPi + 1e-12);
      }
      EXPECT_LT(max_abs_diff(mp::forward_kinematics(s), target), 1e-9) << i;
      found_original = found_original || same_joints_mod_2pi(s, q, 1e-6);
    }
    EXPECT_TRUE(found_original) << i;
  }
  EXPECT_GT(regular, 1990);  // random configurations are almost never singular
}

TEST(Ur5eKinematics, AllEightSolutionsInsideTheWorkspace) {
  const mp::Joints q{-0.2, -2.7, 0.4, 0.8, -2.6, 0.4};
  const Eigen::Isometry3d target = mp::forward_kinematics(q);
  const mp::IkResult ik = mp::inverse_kinematics(target, q);
  ASSERT_EQ(ik.status, mp::IkStatus::kOk);
  ASSERT_EQ(ik.solutions.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_LT(max_abs_diff(mp::forward_kinematics(ik.solutions[i]), target), 1e-9);
    for (std::size_t k = 0; k < i; ++k)  // eight distinct configurations
      EXPECT_FALSE(same_joints_mod_2pi(ik.solutions[i], ik.solutions[k], 1e-3)) << i << " " << k;
  }
}

TEST(Ur5eKinematics, WristSingularityIsFlaggedWithFiniteSolutions) {
  const mp::Joints q{0.3, -1.2, 1.0, -0.7, 0.0, 0.4};  // θ5 = 0: joints 4 and 6 aligned
  const Eigen::Isometry3d target = mp::forward_kinematics(q);
  const mp::IkResult ik = mp::inverse_kinematics(target, q);
  EXPECT_EQ(ik.status, mp::IkStatus::kWristSingular);
  ASSERT_FALSE(ik.solutions.empty());
  for (const mp::Joints& s : ik.solutions) {
    for (double v : s) EXPECT_TRUE(std::isfinite(v));
    EXPECT_LT(max_abs_diff(mp::forward_kinematics(s), target), 1e-9);
  }
}

TEST(Ur5eKinematics, UnreachablePosesGiveNoSolutionNotNan) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 1.5, 0.3, 0.2;  // beyond the 0.85 m reach
  EXPECT_EQ(mp::inverse_kinematics(far).status, mp::IkStatus::kUnreachable);
  EXPECT_TRUE(mp::inverse_kinematics(far).solutions.empty());

  // Flange pointing along z with the wrist centre on joint 1's axis: inside the d4 cylinder.
  Eigen::Isometry3d inside = Eigen::Isometry3d::Identity();
  inside.translation() << 0.0, 0.0, 0.5;
  EXPECT_EQ(mp::inverse_kinematics(inside).status, mp::IkStatus::kUnreachable);

  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation() << std::nan(""), 0, 0;
  EXPECT_THROW(mp::inverse_kinematics(nan), harc::InvalidArgument);
  Eigen::Isometry3d skewed = Eigen::Isometry3d::Identity();
  skewed.linear()(0, 1) = 0.5;
  EXPECT_THROW(mp::inverse_kinematics(skewed), harc::InvalidArgument);
}

TEST(ArmModel, SelectsTheSolutionClosestToTheSeedWithinLimits) {
  const Eigen::Isometry3d mount = Eigen::Isometry3d(Eigen::Translation3d(0.2, 1.0, 1.5)) *
                                  Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX());
  const mp::ArmModel arm(mount, full_limits(), mp::Tool{0.15, 0.045});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  auto dist2 = [](const mp::Joints& x, const mp::Joints& y) {
    double s = 0;
    for (std::size_t j = 0; j < 6; ++j) s += (x[j] - y[j]) * (x[j] - y[j]);
    return s;
  };
  int original_chosen = 0;
  for (int i = 0; i < 500; ++i) {
    const mp::Joints q = random_joints(rng, 1.9 * kPi);  // beyond ±π: needs the 2π shift
    mp::Joints seed = q;
    for (double& v : seed) v += noise(rng);
    const Eigen::Isometry3d tcp = arm.tcp_in_world(q);
    EXPECT_LT(
        max_abs_diff(tcp, mount * mp::forward_kinematics(q) * Eigen::Translation3d(0, 0, 0.15)),
        1e-12);
    const auto all = arm.inverse_kinematics(tcp, seed);
    ASSERT_FALSE(all.within_limits.empty()) << i;
    for (const mp::Joints& s : all.within_limits) {
      EXPECT_TRUE(arm.limits().contains(s));
      EXPECT_LT(max_abs_diff(arm.tcp_in_world(s), tcp), 1e-9);
    }
    for (std::size_t k = 1; k < all.within_limits.size(); ++k)
      EXPECT_LE(dist2(all.within_limits[k - 1], seed), dist2(all.within_limits[k], seed));
    const auto best = arm.closest_solution(tcp, seed);
    ASSERT_TRUE(best.has_value());
    // q itself (shifted by 2π where its raw angle wraps) is a candidate, so the choice is
    // never farther from the seed; near a branch boundary another branch may be nearer.
    EXPECT_LE(dist2(*best, seed), dist2(q, seed) + 1e-12) << i;
    bool is_q = true;
    for (std::size_t j = 0; j < 6; ++j) is_q = is_q && std::abs((*best)[j] - q[j]) < 1e-6;
    original_chosen += is_q;
  }
  EXPECT_GT(original_chosen, 480);
}

TEST(ArmModel, JointLimitsFilterSolutions) {
  mp::JointLimits limits = full_limits();
  limits.min_position[2] = 0.0;  // elbow on one side only
  limits.max_position[2] = kPi;
  const mp::ArmModel arm(Eigen::Isometry3d::Identity(), limits, mp::Tool{});
  const mp::Joints q{-0.2, -2.7, 0.4, 0.8, -2.6, 0.4};  // a pose with 8 solutions
  const auto s = arm.inverse_kinematics(arm.tcp_in_world(q), q);
  ASSERT_EQ(s.status, mp::IkStatus::kOk);
  EXPECT_EQ(s.within_limits.size(), 4u);  // the 4 elbow-down solutions are dropped
  for (const mp::Joints& j : s.within_limits) EXPECT_GE(j[2], 0.0);

  limits.min_position[2] = limits.max_position[2] = 3.0;  // a joint that cannot reach q
  const mp::ArmModel stuck(Eigen::Isometry3d::Identity(), limits, mp::Tool{});
  EXPECT_FALSE(stuck.closest_solution(arm.tcp_in_world(q), q).has_value());
}

TEST(ArmModel, RejectsBadLimitsAndTool) {
  mp::JointLimits l = full_limits();
  l.max_speed[3] = 0;
  EXPECT_THROW(mp::ArmModel(Eigen::Isometry3d::Identity(), l, {}), harc::InvalidArgument);
  l = full_limits();
  l.min_position[0] = 1;
  l.max_position[0] = 0;
  EXPECT_THROW(mp::ArmModel(Eigen::Isometry3d::Identity(), l, {}), harc::InvalidArgument);
  EXPECT_THROW(mp::ArmModel(Eigen::Isometry3d::Identity(), full_limits(), mp::Tool{-0.1, 0}),
               harc::InvalidArgument);
}

TEST(ArmModel, CapsulesFollowTheLinks) {
  const mp::ArmModel arm(Eigen::Isometry3d::Identity(), full_limits(), mp::Tool{0.15, 0.045});
  const mp::Joints q{0.3, -1.1, 0.9, -1.4, -1.6, 0.5};
  const auto caps = arm.world_capsules(q);
  ASSERT_EQ(caps.size(), 9u);  // 8 links + tool
  const auto frames = mp::link_frames(q);
  // The base column ends at the shoulder axis, the tool capsule at the TCP.
  EXPECT_LT((caps[0].b - frames[1].translation()).norm(), 1e-12);
  EXPECT_LT((caps[8].b - arm.tcp_in_world(q).translation()).norm(), 1e-12);
  // The upper arm and forearm tubes are parallel to their DH links at the physical offsets.
  const Eigen::Vector3d upper_dir = (caps[2].b - caps[2].a).normalized();
  const Eigen::Vector3d dh_upper = (frames[2].translation() - frames[1].translation()).normalized();
  EXPECT_NEAR(upper_dir.dot(dh_upper), 1.0, 1e-12);
  EXPECT_NEAR((caps[2].b - frames[2].translation()).norm(), 0.138, 1e-12);
  EXPECT_NEAR((caps[4].b - frames[3].translation()).norm(), 0.007, 1e-12);
  // Consecutive capsules touch: the chain has no gaps a hand could pass through.
  for (std::size_t i = 0; i + 1 < caps.size(); ++i)
    EXPECT_LT((caps[i].b - caps[i + 1].a).norm(), 1e-12) << i;
}
