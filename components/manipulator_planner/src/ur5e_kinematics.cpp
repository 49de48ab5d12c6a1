#include "harc/manipulator_planner/ur5e_kinematics.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <cmath>

namespace harc::manipulator_planner {
namespace {

constexpr double kPi = 3.141592653589793;

double wrap(double angle) {
  double w = std::remainder(angle, 2 * kPi);  // [−π, π]
  if (w <= -kPi) w += 2 * kPi;
  return w;
}

/// acos of a value that rounding may have pushed just past ±1; nullopt-like NaN guard:
/// returns false when |x| is beyond 1 by more than rounding.
bool safe_acos(double x, double* out) {
  constexpr double kSlack = 1e-12;
  if (!(std::abs(x) <= 1 + kSlack)) return false;
  *out = std::acos(std::clamp(x, -1.0, 1.0));
  return true;
}

}  // namespace

Eigen::Isometry3d dh_transform(int joint, double theta) {
  HARC_THROW_UNLESS(joint >= 0 && joint < 6, joint);
  const auto i = static_cast<std::size_t>(joint);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(Ur5eDh::kAlpha[i]), sa = std::sin(Ur5eDh::kAlpha[i]);
  Eigen::Matrix4d m;
  m << ct, -st * ca, st * sa, Ur5eDh::kA[i] * ct,  //
      st, ct * ca, -ct * sa, Ur5eDh::kA[i] * st,   //
      0, sa, ca, Ur5eDh::kD[i],                    //
      0, 0, 0, 1;
  return Eigen::Isometry3d(m);
}

std::array<Eigen::Isometry3d, 7> link_frames(const Joints& q) {
  std::array<Eigen::Isometry3d, 7> t;
  t[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    t[k + 1] = t[k] * dh_transform(i, q[k]);
  }
  return t;
}

Eigen::Isometry3d forward_kinematics(const Joints& q) { return link_frames(q)[6]; }

const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::kOk: return "ok";
    case IkStatus::kWristSingular: return "wrist_singular";
    case IkStatus::kUnreachable: return "unreachable";
  }
  return "?";
}

IkResult inverse_kinematics(const Eigen::Isometry3d& flange_in_base, const Joints& seed,
                            double singular_tolerance) {
  const Eigen::Matrix3d r = flange_in_base.linear();
  const Eigen::Vector3d p = flange_in_base.translation();
  HARC_THROW_UNLESS(r.allFinite() && p.allFinite(), "flange pose must be finite");
  const double orthonormality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  HARC_THROW_UNLESS(orthonormality < 1e-6 && r.determinant() > 0, orthonormality);
  HARC_THROW_UNLESS(singular_tolerance >= 0, singular_tolerance);

  const auto& d = Ur5eDh::kD;
  const auto& a = Ur5eDh::kA;
  IkResult result;
  bool singular = false;

  // θ1: the wrist centre p05 must lie on the plane at distance d4 from joint 1's axis.
  const Eigen::Vector3d p05 = p - d[5] * r.col(2);
  const double radial = std::hypot(p05.x(), p05.y());
  double phi = 0;
  if (radial < d[3] - 1e-12 || !safe_acos(d[3] / radial, &phi)) return result;
  const double psi = std::atan2(p05.y(), p05.x());
  for (const double sign1 : {1.0, -1.0}) {
    const double t1 = psi + sign1 * phi + kPi / 2;
    const double s1 = std::sin(t1), c1 = std::cos(t1);
    // θ5: the flange's offset from the plane of joints 2–4.
    double acos5 = 0;
    if (!safe_acos((p.x() * s1 - p.y() * c1 - d[3]) / d[5], &acos5)) continue;
    for (const double sign5 : {1.0, -1.0}) {
      const double t5 = sign5 * acos5;
      const double s5 = std::sin(t5);
      double t6 = seed[5];
      if (std::abs(s5) > singular_tolerance) {
        // Hawkins (eq. for θ6) with ^6T_0's axes: X60 = row 0 of R, Y60 = row 1 of R.
        const double y = (-r(0, 1) * s1 + r(1, 1) * c1) / s5;
        const double x = (r(0, 0) * s1 - r(1, 0) * c1) / s5;
        t6 = std::atan2(y, x);
      } else {
        singular = true;
      }
      // Planar chain of joints 2–4 in frame 1: ^1T_4 = ^1T_0 · ^0T_6 · ^6T_5 · ^5T_4.
      const Eigen::Isometry3d t14 = dh_transform(0, t1).inverse() * flange_in_base *
                                    dh_transform(5, t6).inverse() * dh_transform(4, t5).inverse();
      const double px = t14.translation().x(), py = t14.translation().y();
      const double reach2 = px * px + py * py;
      double acos3 = 0;
      if (!safe_acos((reach2 - a[1] * a[1] - a[2] * a[2]) / (2 * a[1] * a[2]), &acos3)) continue;
      for (const double sign3 : {1.0, -1.0}) {
        const double t3 = sign3 * acos3;
        const double t2 =
            std::atan2(py, px) - std::atan2(a[2] * std::sin(t3), a[1] + a[2] * std::cos(t3));
        const Eigen::Isometry3d t34 = (dh_transform(1, t2) * dh_transform(2, t3)).inverse() * t14;
        const double t4 = std::atan2(t34.linear()(1, 0), t34.linear()(0, 0));
        result.solutions.push_back({wrap(t1), wrap(t2), wrap(t3), wrap(t4), wrap(t5), wrap(t6)});
      }
    }
  }
  if (result.solutions.empty()) return result;
  result.status = singular ? IkStatus::kWristSingular : IkStatus::kOk;
  return result;
}

}  // namespace harc::manipulator_planner
