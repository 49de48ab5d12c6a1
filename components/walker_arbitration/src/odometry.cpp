#include "harc/walker_arbitration/odometry.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstdlib>

#include "harc/base/check.hpp"

namespace harc::walker_arbitration {

namespace {

using Matrix3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Matrix3 to_matrix(const Covariance3& c) { return Eigen::Map<const Matrix3>(c.data()); }

Covariance3 to_array(const Matrix3& m) {
  Covariance3 c{};
  Eigen::Map<Matrix3>(c.data()) = 0.5 * (m + m.transpose());  // keep it exactly symmetric
  return c;
}

bool finite(const Covariance3& c) {
  for (double v : c)
    if (!std::isfinite(v)) return false;
  return true;
}

/// Finite, symmetric and positive definite (what a covariance must be to be inverted).
bool valid_covariance(const Covariance3& c) {
  if (!finite(c)) return false;
  const Matrix3 m = to_matrix(c);
  if (!m.isApprox(m.transpose(), 1e-9)) return false;
  return Eigen::LLT<Matrix3>(m).info() == Eigen::Success;
}

}  // namespace

Odometry::Odometry(const OdometryConfig& config, Pose2 start, Covariance3 start_covariance)
    : config_(config), pose_(start), covariance_(start_covariance) {
  const WalkerGeometry& g = config.geometry;
  HARC_THROW_UNLESS(g.wheelbase > 0 && g.rear_track > 0 && g.front_track > 0 &&
                        g.wheel_radius > 0 && g.encoder_counts_per_rev > 0 && g.max_steering > 0 &&
                        g.max_steering < M_PI / 2,
                    g.wheelbase, g.rear_track, g.front_track, g.wheel_radius,
                    g.encoder_counts_per_rev, g.max_steering);
  HARC_THROW_UNLESS(config.steering_yaw_weight >= 0 && config.steering_yaw_weight <= 1,
                    config.steering_yaw_weight);
  HARC_THROW_UNLESS(config.max_step_m > 0 && config.distance_noise >= 0 &&
                        config.heading_noise >= 0 && config.fix_gate > 0,
                    config.max_step_m, config.distance_noise, config.heading_noise,
                    config.fix_gate);
  HARC_THROW_UNLESS(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.theta),
                    start.x, start.y, start.theta);
  HARC_THROW_UNLESS(valid_covariance(start_covariance), "start covariance");
}

OdometryStatus Odometry::update(const WheelReading& reading, double dt) {
  const WalkerGeometry& g = config_.geometry;
  if (!std::isfinite(reading.alpha[0]) || !std::isfinite(reading.alpha[1]) ||
      std::fabs(reading.alpha[0]) > M_PI / 2 || std::fabs(reading.alpha[1]) > M_PI / 2 ||
      !(dt > 0.0) || !std::isfinite(dt)) {
    ++refused_readings_;
    return OdometryStatus::kRefused;
  }
  if (!have_ticks_) {
    last_ticks_ = reading.ticks;
    have_ticks_ = true;
    return OdometryStatus::kFirstReading;
  }
  const double metres_per_count = 2.0 * M_PI * g.wheel_radius / g.encoder_counts_per_rev;
  double ds_wheel[2];
  for (int i = 0; i < 2; ++i) {
    // Differences of accumulated counts; a jump beyond max_step_m (a reset encoder, a corrupt
    // frame) is refused, and the origin moves on so that one bad reading costs one step.
    const double counts = static_cast<double>(reading.ticks[static_cast<std::size_t>(i)]) -
                          static_cast<double>(last_ticks_[static_cast<std::size_t>(i)]);
    ds_wheel[i] = counts * metres_per_count;
  }
  last_ticks_ = reading.ticks;
  if (std::fabs(ds_wheel[0]) > config_.max_step_m || std::fabs(ds_wheel[1]) > config_.max_step_m) {
    ++refused_readings_;
    return OdometryStatus::kRefused;
  }
  const double ds = 0.5 * (ds_wheel[0] + ds_wheel[1]);
  const double dtheta_rear = (ds_wheel[0] - ds_wheel[1]) / g.rear_track;
  const double dtheta_steer =
      ds * (std::tan(reading.alpha[0]) + std::tan(reading.alpha[1])) / (2.0 * g.wheelbase);
  const double w = config_.steering_yaw_weight;
  const double dtheta = w * dtheta_steer + (1.0 - w) * dtheta_rear;

  const double mid = pose_.theta + 0.5 * dtheta;
  const double c = std::cos(mid), s = std::sin(mid);
  pose_.x += ds * c;
  pose_.y += ds * s;
  pose_.theta += dtheta;
  v_ = ds / dt;
  omega_ = dtheta / dt;

  Matrix3 f = Matrix3::Identity();
  f(0, 2) = -ds * s;
  f(1, 2) = ds * c;
  const double travelled = std::fabs(ds);
  Matrix3 q = Matrix3::Zero();
  q(0, 0) = q(1, 1) = config_.distance_noise * config_.distance_noise * travelled;
  q(2, 2) = config_.heading_noise * config_.heading_noise * travelled;
  covariance_ = to_array(f * to_matrix(covariance_) * f.transpose() + q);
  return OdometryStatus::kIntegrated;
}

FixStatus Odometry::apply_fix(const PoseFix& fix) {
  if (!std::isfinite(fix.pose.x) || !std::isfinite(fix.pose.y) || !std::isfinite(fix.pose.theta) ||
      !valid_covariance(fix.covariance)) {
    ++refused_fixes_;
    return FixStatus::kRefusedCovariance;
  }
  const Matrix3 p = to_matrix(covariance_);
  const Matrix3 s = p + to_matrix(fix.covariance);
  const Eigen::Vector3d y(fix.pose.x - pose_.x, fix.pose.y - pose_.y,
                          wrap_angle(fix.pose.theta - pose_.theta));
  const Eigen::LLT<Matrix3> s_llt(s);
  if (s_llt.info() != Eigen::Success || !(y.dot(s_llt.solve(y)) <= config_.fix_gate)) {
    ++refused_fixes_;
    return FixStatus::kRefusedGate;
  }
  // K = P S⁻¹ = (S⁻¹ P)ᵀ, both symmetric.
  const Matrix3 k = s_llt.solve(p).transpose();
  const Eigen::Vector3d dx = k * y;
  pose_.x += dx(0);
  pose_.y += dx(1);
  pose_.theta += dx(2);
  covariance_ = to_array((Matrix3::Identity() - k) * p);
  ++applied_fixes_;
  return FixStatus::kApplied;
}

void Odometry::reset(Pose2 pose, const Covariance3& covariance) {
  HARC_THROW_UNLESS(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta),
                    pose.x, pose.y, pose.theta);
  HARC_THROW_UNLESS(valid_covariance(covariance), "covariance");
  pose_ = pose;
  covariance_ = covariance;
}

}  // namespace harc::walker_arbitration
