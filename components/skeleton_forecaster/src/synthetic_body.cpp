#include "synthetic_body.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace harc::skeleton::synth {

double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Body make_body(const SubjectProfile& s) {
  const double h = s.height_scale, a = s.height_scale * s.arm_scale;
  return {0.22 * h, 0.24 * h, 0.07 * h, 0.16 * h, 0.18 * h, 0.09 * h, 0.29 * a,
          0.26 * a, 0.08 * a, 0.07 * a, 0.05 * a, 0.43 * h, 0.43 * h, 0.14 * h};
}

Vec3 two_bone_elbow(const Vec3& shoulder, Vec3& wrist, double a, double b, const Vec3& pole) {
  Vec3 d = wrist - shoulder;
  double dist = d.norm();
  const double lo = std::abs(a - b) + 1e-3, hi = a + b - 1e-3;
  if (dist > hi) {  // out of reach: the wrist stops at full stretch
    wrist = shoulder + d * (hi / dist);
    d = wrist - shoulder;
    dist = hi;
  }
  dist = std::max(dist, lo);
  const Vec3 u = d.normalized();
  const double cos_a = std::clamp((a * a + dist * dist - b * b) / (2 * a * dist), -1.0, 1.0);
  Vec3 v = pole - pole.dot(u) * u;
  if (v.norm() < 1e-6) v = Vec3(0, 0, -1) - u.z() * u;
  v.normalize();
  return shoulder + a * cos_a * u + a * std::sqrt(1 - cos_a * cos_a) * v;
}

Pose body_pose(const Body& B, bool seated, const Vec3& root, const Vec3& wl_in, const Vec3& wr_in,
               const PostureExtras& extras) {
  Vec3 wl = wl_in, wr = wr_in;
  // torso: lean forward for far targets, turn towards the busier hand
  const double reach = 0.85 * (B.upper_arm + B.forearm);
  const Vec3 sh0 = root + Vec3(0, 0, B.spine1 + B.spine2);
  const double need = std::max({0.0, (wl - sh0).norm() - reach, (wr - sh0).norm() - reach});
  double lean = std::clamp(0.12 + 1.6 * need, 0.0, 0.7);
  if (extras.lean != 0.0) lean = std::clamp(lean + extras.lean, -0.2, 0.8);
  const Vec3 mid = 0.5 * (wl + wr);
  double yaw = 0.35 * std::atan2(mid.x() - root.x(), std::max(0.1, mid.y() - root.y()));
  if (extras.yaw != 0.0) yaw += extras.yaw;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(-lean, Vec3::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(0.6 * yaw, Vec3::UnitZ()).toRotationMatrix();
  Pose P;
  auto set = [&](int j, const Vec3& v) { P.row(j) = v.transpose(); };
  set(kSpineBase, root);
  const Vec3 spine_mid = root + R * Vec3(0, 0, B.spine1);
  const Vec3 spine_sh = root + R * Vec3(0, 0, B.spine1 + B.spine2);
  set(kSpineMid, spine_mid);
  set(kSpineShoulder, spine_sh);
  const Vec3 neck = spine_sh + R * Vec3(0, 0.01, B.neck);
  set(kNeck, neck);
  const Vec3 look = wr - neck;  // head pitches towards the work
  const double pitch = std::clamp(0.5 * std::atan2(-look.z(), std::max(0.1, look.y())), 0.0, 0.5);
  if (extras.head_yaw != 0.0)
    set(kHead, neck + Eigen::AngleAxisd(0.6 * yaw + extras.head_yaw, Vec3::UnitZ()) *
                          Eigen::AngleAxisd(-pitch, Vec3::UnitX()) * Vec3(0, 0.02, B.head));
  else set(kHead, neck + Ry * Eigen::AngleAxisd(-pitch, Vec3::UnitX()) * Vec3(0, 0.02, B.head));
  const Vec3 shl = spine_sh + R * Vec3(-B.shoulder_w, 0, -0.02),
             shr = spine_sh + R * Vec3(B.shoulder_w, 0, -0.02);
  set(kShoulderL, shl);
  set(kShoulderR, shr);
  auto arm = [&](const Vec3& sh, Vec3 w, double side, int je, int jw, int jh, int jt, int jth) {
    const Vec3 e = two_bone_elbow(sh, w, B.upper_arm, B.forearm, Vec3(0.7 * side, -0.25, -1.0));
    const Vec3 fwd = (w - e).normalized();
    Vec3 hand_dir = (fwd + Vec3(0, 0, -0.35)).normalized();
    set(je, e);
    set(jw, w);
    const Vec3 h = w + B.hand * hand_dir;
    set(jh, h);
    set(jt, h + B.tip * hand_dir);
    const Vec3 inward = Vec3(-side, 0, 0.4).normalized();
    set(jth, w + 0.6 * B.hand * hand_dir +
                 B.thumb * (inward - inward.dot(hand_dir) * hand_dir).normalized());
  };
  arm(shl, wl, -1.0, kElbowL, kWristL, kHandL, kHandTipL, kThumbL);
  arm(shr, wr, 1.0, kElbowR, kWristR, kHandR, kHandTipR, kThumbR);
  const Eigen::Matrix3d Rp = Eigen::AngleAxisd(0.3 * yaw, Vec3::UnitZ()).toRotationMatrix();
  for (int side = -1; side <= 1; side += 2) {
    const bool left = side < 0;
    const Vec3 hip = root + Rp * Vec3(side * B.hip_w, 0, -0.04);
    Vec3 knee, ankle;
    if (seated) {
      knee = hip + Vec3(side * 0.05, B.thigh * 0.97, 0.03);
      ankle = knee + Vec3(0, 0.08, -B.shank);
    } else {
      knee = hip + Vec3(side * 0.02, 0.03, -B.thigh);
      ankle = knee + Vec3(0, -0.03, -B.shank);
    }
    set(left ? kHipL : kHipR, hip);
    set(left ? kKneeL : kKneeR, knee);
    set(left ? kAnkleL : kAnkleR, ankle);
    set(left ? kFootL : kFootR, ankle + Vec3(side * 0.02, B.foot, -0.04));
  }
  return P;
}

Frame KinectSensor::measure(const Pose& P, double t, bool is_lost, std::mt19937_64& rng) {
  auto& n01 = n01_;
  auto& u01 = u01_;
  Frame fr;
  fr.t = t;
  for (int j = 0; j < kJoints; ++j) {
    const bool distal = j == kHandL || j == kHandR || j == kHandTipL || j == kHandTipR ||
                        j == kThumbL || j == kThumbR || j == kWristL || j == kWristR;
    const double k = distal ? 1.6 : 1.0;
    for (int c = 0; c < 3; ++c)
      bias_(j, c) = 0.97 * bias_(j, c) + 0.243 * 0.004 * noise_scale_ * k * n01(rng);
    auto& d = dropped_[static_cast<std::size_t>(j)];
    const double base_rate = (distal ? 0.004 : 0.0004) * subject_.drop_rate;
    if (d == 0 && u01(rng) < base_rate) d = 3 + static_cast<int>(27 * u01(rng));
    Vec3 meas = P.row(j).transpose() + bias_.row(j).transpose() +
                subject_.noise_m * k * Vec3(n01(rng), n01(rng), n01(rng));
    Tracking st = Tracking::kTracked;
    if (d > 0) {
      --d;
      // Kinect keeps reporting a guess for a dropped joint: the last value plus a wander
      st = u01(rng) < 0.5 ? Tracking::kNotTracked : Tracking::kInferred;
      meas = last_.row(j).transpose() + 0.01 * Vec3(n01(rng), n01(rng), n01(rng));
    }
    if (is_lost) st = Tracking::kNotTracked;
    fr.position.row(j) = meas.transpose();
    fr.tracking[static_cast<std::size_t>(j)] = st;
  }
  if (first_) last_ = fr.position, first_ = false;
  for (int j = 0; j < kJoints; ++j)
    if (fr.tracking[static_cast<std::size_t>(j)] == Tracking::kTracked)
      last_.row(j) = fr.position.row(j);
  return fr;
}

}  // namespace harc::skeleton::synth
