#include "harc/skeleton/skeleton.hpp"

#include <algorithm>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {
namespace {

constexpr std::array<const char*, kJoints> kNames = {
    "SpineBase",     "SpineMid",    "Neck",      "Head",          "ShoulderLeft",
    "ElbowLeft",     "WristLeft",   "HandLeft",  "ShoulderRight", "ElbowRight",
    "WristRight",    "HandRight",   "HipLeft",   "KneeLeft",      "AnkleLeft",
    "FootLeft",      "HipRight",    "KneeRight", "AnkleRight",    "FootRight",
    "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight",  "ThumbRight"};

constexpr std::array<int, kJoints> kParents = {
    -1,      kSpineBase,     kSpineShoulder, kNeck,   kSpineShoulder, kShoulderL, kElbowL,
    kWristL, kSpineShoulder, kShoulderR,     kElbowR, kWristR,        kSpineBase, kHipL,
    kKneeL,  kAnkleL,        kSpineBase,     kHipR,   kKneeR,         kAnkleR,    kSpineMid,
    kHandL,  kHandL,         kHandR,         kHandR};

constexpr std::array<const char*, kAzureJoints> kAzureNames = {
    "PELVIS",        "SPINE_NAVEL",    "SPINE_CHEST",    "NECK",        "CLAVICLE_LEFT",
    "SHOULDER_LEFT", "ELBOW_LEFT",     "WRIST_LEFT",     "HAND_LEFT",   "HANDTIP_LEFT",
    "THUMB_LEFT",    "CLAVICLE_RIGHT", "SHOULDER_RIGHT", "ELBOW_RIGHT", "WRIST_RIGHT",
    "HAND_RIGHT",    "HANDTIP_RIGHT",  "THUMB_RIGHT",    "HIP_LEFT",    "KNEE_LEFT",
    "ANKLE_LEFT",    "FOOT_LEFT",      "HIP_RIGHT",      "KNEE_RIGHT",  "ANKLE_RIGHT",
    "FOOT_RIGHT",    "HEAD",           "NOSE",           "EYE_LEFT",    "EAR_LEFT",
    "EYE_RIGHT",     "EAR_RIGHT"};

// Azure index for each Kinect v2 joint; -1: SpineShoulder, built from the clavicles (4, 11).
constexpr std::array<int, kJoints> kFromAzure = {0,  1,  3,  26, 5,  6,  7,  8,  12, 13, 14, 15, 18,
                                                 19, 20, 21, 22, 23, 24, 25, -1, 9,  10, 16, 17};

Tracking from_confidence(int c) {
  if (c >= 2) return Tracking::kTracked;
  if (c == 1) return Tracking::kInferred;
  return Tracking::kNotTracked;
}

void check_joint(int joint) {
  if (joint < 0 || joint >= kJoints)
    throw SkeletonError("joint index " + std::to_string(joint) + " outside [0, 25)");
}

}  // namespace

const char* joint_name(int joint) {
  check_joint(joint);
  return kNames[static_cast<std::size_t>(joint)];
}

int joint_parent(int joint) {
  check_joint(joint);
  return kParents[static_cast<std::size_t>(joint)];
}

std::vector<std::pair<int, int>> bones() {
  std::vector<std::pair<int, int>> b;
  for (int j = 1; j < kJoints; ++j) b.emplace_back(j, kParents[static_cast<std::size_t>(j)]);
  return b;
}

const char* azure_joint_name(int joint) {
  if (joint < 0 || joint >= kAzureJoints)
    throw SkeletonError("Azure joint index " + std::to_string(joint) + " outside [0, 32)");
  return kAzureNames[static_cast<std::size_t>(joint)];
}

Frame azure_to_kinect_v2(const Eigen::Matrix<double, kAzureJoints, 3, Eigen::RowMajor>& azure,
                         const std::array<int, kAzureJoints>& conf) {
  Frame f;
  for (int j = 0; j < kJoints; ++j) {
    const int a = kFromAzure[static_cast<std::size_t>(j)];
    if (a >= 0) {
      f.position.row(j) = azure.row(a);
      f.tracking[static_cast<std::size_t>(j)] = from_confidence(conf[static_cast<std::size_t>(a)]);
    } else {
      f.position.row(j) = 0.5 * (azure.row(4) + azure.row(11));
      f.tracking[static_cast<std::size_t>(j)] = from_confidence(std::min(conf[4], conf[11]));
    }
  }
  return f;
}

bool all_finite(const Pose& p) { return p.allFinite(); }

}  // namespace harc::skeleton
