#pragma once
// Internal to the synthetic generators (synthetic.cpp, synthetic_workcell.cpp): the body model
// shared by both presets — limb lengths from a subject profile, minimum-jerk profile, two-bone
// arm IK and the pose of all 25 joints from the root and the two wrists.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>

#include "harc/skeleton/synthetic.hpp"

namespace harc::skeleton::synth {

using Vec3 = Eigen::Vector3d;
inline constexpr double kPi = 3.14159265358979323846;

/// Minimum-jerk position profile 10s³ − 15s⁴ + 6s⁵ on s ∈ [0, 1] (Flash & Hogan 1985).
double min_jerk(double s);

/// SplitMix64-style mixing of two seeds (generator streams per subject and session).
std::uint64_t mix(std::uint64_t a, std::uint64_t b);

struct Body {
  double spine1, spine2, neck, head, shoulder_w, hip_w, upper_arm, forearm, hand, tip, thumb, thigh,
      shank, foot;
};
Body make_body(const SubjectProfile& s);

/// Elbow of a two-bone arm (upper arm a, forearm b) bent towards `pole`; a wrist out of reach is
/// pulled back to full stretch (written back into *wrist).
Vec3 two_bone_elbow(const Vec3& shoulder, Vec3& wrist, double a, double b, const Vec3& pole);

/// Posture beyond what follows from the wrists (the workcell preset; zero = thesis preset).
struct PostureExtras {
  double lean = 0.0;      ///< extra forward lean, rad
  double yaw = 0.0;       ///< extra torso turn, rad
  double head_yaw = 0.0;  ///< head turn, rad (looking around)
};

/// All 25 joints from the root (SpineBase), the two wrist targets and the posture extras:
/// torso leans towards far targets and turns towards the hands, head pitches towards the work,
/// elbows by two-bone IK, legs seated or standing.
Pose body_pose(const Body& B, bool seated, const Vec3& root, const Vec3& wrist_l,
               const Vec3& wrist_r, const PostureExtras& extras = {});

/// Kinect v2-like sensor model of the thesis preset: white noise σ = noise_m (×1.6 on wrists and
/// hands), a slowly drifting per-joint bias (AR(1), 0.97 per frame), dropout bursts of 3–30
/// frames (mostly distal joints) reported not tracked or inferred with a wandering guess.
class KinectSensor {
 public:
  KinectSensor(const SubjectProfile& subject, double noise_scale)
      : subject_(subject), noise_scale_(noise_scale) {}
  /// The measured frame of true pose P at time t (all joints not tracked when `lost`).
  Frame measure(const Pose& P, double t, bool lost, std::mt19937_64& rng);

 private:
  const SubjectProfile& subject_;
  double noise_scale_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
  Pose bias_ = Pose::Zero();            // slowly varying per-joint tracking error (AR(1))
  std::array<int, kJoints> dropped_{};  // frames left of a dropout burst
  Pose last_ = Pose::Zero();
  bool first_ = true;
};

/// The workcell preset's session (synthetic_workcell.cpp).
Sequence generate_workcell_session(const GeneratorConfig& cfg, const SubjectProfile& subject,
                                   int session);

}  // namespace harc::skeleton::synth
