#pragma once
// Skeleton model: the Kinect v2 25-joint layout the thesis uses (ch. 5.3, HA4M data), the
// Azure Kinect 32-joint layout of HA4M's sensor and the mapping between them, and the value
// types every other part of the forecaster passes around.
//
// Frames: positions are metres in the frame named by Sequence::frame_id. The synthetic
// generator writes "world": x to the person's right, y forward (towards the table), z up.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace harc::skeleton {

inline constexpr int kJoints = 25;       ///< Kinect v2 layout
inline constexpr int kAzureJoints = 32;  ///< Azure Kinect body tracking (K4ABT) layout

/// Kinect v2 joint order (JointType_*), thesis layout.
enum Joint : int {
  kSpineBase = 0,
  kSpineMid = 1,
  kNeck = 2,
  kHead = 3,
  kShoulderL = 4,
  kElbowL = 5,
  kWristL = 6,
  kHandL = 7,
  kShoulderR = 8,
  kElbowR = 9,
  kWristR = 10,
  kHandR = 11,
  kHipL = 12,
  kKneeL = 13,
  kAnkleL = 14,
  kFootL = 15,
  kHipR = 16,
  kKneeR = 17,
  kAnkleR = 18,
  kFootR = 19,
  kSpineShoulder = 20,
  kHandTipL = 21,
  kThumbL = 22,
  kHandTipR = 23,
  kThumbR = 24,
};

/// Kinect tracking state per joint (the IDL's Joint_.tracking uses the same numbers).
enum class Tracking : std::uint8_t { kNotTracked = 0, kInferred = 1, kTracked = 2 };

/// One pose: row j is joint j's (x, y, z) in metres.
using Pose = Eigen::Matrix<double, kJoints, 3, Eigen::RowMajor>;
using TrackingStates = std::array<Tracking, kJoints>;

struct Frame {
  double t = 0.0;  ///< s since the start of the sequence
  Pose position = Pose::Zero();
  TrackingStates tracking{};  ///< value-initialised: all kNotTracked
};

/// A recording of one person (one subject, one session).
struct Sequence {
  std::string subject;  ///< subject id, the unit of the train/test split
  std::string frame_id = "world";
  std::string workcell;  ///< layout of the recording (empty: unknown), for per-layout results
  double fps = 30.0;
  std::vector<Frame> frames;
};

/// Joint name ("SpineBase", …, Kinect v2 spelling).
const char* joint_name(int joint);
/// Parent of a joint in the kinematic tree (-1 for SpineBase).
int joint_parent(int joint);
/// The 24 bones (child, parent) for plotting and the Graph adjacency.
std::vector<std::pair<int, int>> bones();

/// Azure Kinect (K4ABT_JOINT_*) joint names in SDK order.
const char* azure_joint_name(int joint);

/// Maps an Azure Kinect 32-joint pose to Kinect v2 25 joints. Azure has no SpineShoulder: it is
/// the midpoint of the two clavicles; SpineMid is SPINE_NAVEL; the rest map one to one
/// (HandTip, Thumb, Hand, Wrist, …). Face joints (nose, eyes, ears) are dropped.
/// @param azure 32×3 positions (any unit; the output has the same unit and frame)
/// @param azure_confidence K4ABT confidence per joint (0 none, 1 low, 2 medium, 3 high)
/// @return the pose and its tracking states (medium/high → tracked, low → inferred, none → not
///         tracked; SpineShoulder takes the lower of its two clavicles)
Frame azure_to_kinect_v2(const Eigen::Matrix<double, kAzureJoints, 3, Eigen::RowMajor>& azure,
                         const std::array<int, kAzureJoints>& azure_confidence);

/// True when every coordinate is finite.
bool all_finite(const Pose& p);

}  // namespace harc::skeleton
