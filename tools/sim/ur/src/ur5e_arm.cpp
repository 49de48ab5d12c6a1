#include "harc/ur_sim/ur5e_arm.hpp"

#include <algorithm>
#include <cmath>

namespace harc::ur_sim {
namespace {

using Mat4 = std::array<std::array<double, 4>, 4>;

Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

// Standard DH: Rz(theta) Tz(d) Tx(a) Rx(alpha).
Mat4 dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha),
               sa = std::sin(alpha);
  return Mat4{{{ct, -st * ca, st * sa, a * ct},
               {st, ct * ca, -ct * sa, a * st},
               {0, sa, ca, d},
               {0, 0, 0, 1}}};
}

}  // namespace

Ur5eArm::Ur5eArm(Joints q0, ArmLimits limits) : limits_(limits), q_(q0), target_(q0) {}

void Ur5eArm::servo(const Joints& target) {
  command_ = Command::kServo;
  target_ = target;
}

void Ur5eArm::speed(const Joints& qd) {
  command_ = Command::kSpeed;
  speed_cmd_ = qd;
}

void Ur5eArm::trajectory(std::vector<SimPoint> points) {
  points_ = std::move(points);
  seg_ = 0;
  seg_t_ = 0;
  seg_start_q_ = q_;
  seg_start_qd_ = qd_;
  trajectory_done_ = points_.empty();
  command_ = points_.empty() ? Command::kHold : Command::kTrajectory;
}

void Ur5eArm::move_towards(const Joints& goal, double dt, double vmax) {
  for (size_t j = 0; j < 6; ++j) {
    const double v = std::clamp((goal[j] - q_[j]) / dt, -vmax, vmax);
    qd_[j] = v;
    q_[j] += v * dt;
  }
}

void Ur5eArm::step(double dt, double speed_scaling) {
  if (!(dt > 0)) return;
  const double s = std::clamp(speed_scaling, 0.0, 1.0);
  const double vmax = limits_.max_speed * s;
  switch (command_) {
    case Command::kHold:
      for (size_t j = 0; j < 6; ++j) {
        const double dv = limits_.stop_deceleration * dt;
        qd_[j] = std::abs(qd_[j]) <= dv ? 0.0 : qd_[j] - std::copysign(dv, qd_[j]);
        q_[j] += qd_[j] * dt;
      }
      target_ = q_;
      break;
    case Command::kServo: move_towards(target_, dt, vmax); break;
    case Command::kSpeed:
      for (size_t j = 0; j < 6; ++j) {
        qd_[j] = std::clamp(speed_cmd_[j], -vmax, vmax);
        q_[j] += qd_[j] * dt;
      }
      target_ = q_;
      break;
    case Command::kTrajectory: {
      seg_t_ += dt * s;  // speed scaling slows trajectory time
      while (seg_ < points_.size() && seg_t_ >= points_[seg_].duration) {
        seg_t_ -= points_[seg_].duration;
        seg_start_q_ = points_[seg_].q;
        seg_start_qd_ = points_[seg_].qd;
        ++seg_;
      }
      if (seg_ >= points_.size()) {
        target_ = points_.back().q;
        move_towards(target_, dt, vmax);
        double err = 0;
        for (size_t j = 0; j < 6; ++j) err = std::max(err, std::abs(q_[j] - target_[j]));
        if (err < 1e-6) {
          trajectory_done_ = true;
          qd_ = Joints{};
          command_ = Command::kHold;
        }
        break;
      }
      // Cubic Hermite between the segment's end points.
      const auto& p = points_[seg_];
      const double T = p.duration, u = seg_t_ / T;
      const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
      const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
      for (size_t j = 0; j < 6; ++j)
        target_[j] =
            h00 * seg_start_q_[j] + h10 * T * seg_start_qd_[j] + h01 * p.q[j] + h11 * T * p.qd[j];
      move_towards(target_, dt, vmax);
      break;
    }
  }
}

std::array<double, 6> Ur5eArm::forward_kinematics(const Joints& q) {
  constexpr double kPi = 3.141592653589793;
  static constexpr double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  static constexpr double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  static constexpr double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Mat4 t{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
  for (int i = 0; i < 6; ++i) t = mul(t, dh(q[static_cast<size_t>(i)], d[i], a[i], alpha[i]));
  // Rotation matrix → rotation vector (axis × angle).
  const double tr = t[0][0] + t[1][1] + t[2][2];
  const double angle = std::acos(std::clamp((tr - 1) / 2, -1.0, 1.0));
  std::array<double, 3> r{0, 0, 0};
  if (angle > 1e-9 && angle < kPi - 1e-6) {
    const double k = angle / (2 * std::sin(angle));
    r = {k * (t[2][1] - t[1][2]), k * (t[0][2] - t[2][0]), k * (t[1][0] - t[0][1])};
  } else if (angle >= kPi - 1e-6) {
    // Near π: axis from the diagonal.
    const double x = std::sqrt(std::max(0.0, (t[0][0] + 1) / 2)),
                 y = std::sqrt(std::max(0.0, (t[1][1] + 1) / 2)),
                 z = std::sqrt(std::max(0.0, (t[2][2] + 1) / 2));
    r = {angle * x, angle * std::copysign(y, t[0][1] + t[1][0]),
         angle * std::copysign(z, t[0][2] + t[2][0])};
  }
  return {t[0][3], t[1][3], t[2][3], r[0], r[1], r[2]};
}

}  // namespace harc::ur_sim
