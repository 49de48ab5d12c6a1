#include "harc/skeleton/skeleton.hpp"

#include <gtest/gtest.h>

#include <set>

#include "harc/skeleton/error.hpp"

using namespace harc::skeleton;

TEST(Skeleton, KinectV2TreeIsATreeRootedAtSpineBase) {
  EXPECT_EQ(joint_parent(kSpineBase), -1);
  for (int j = 1; j < kJoints; ++j) {
    int p = j, steps = 0;
    while (p != kSpineBase && steps++ < kJoints) p = joint_parent(p);
    EXPECT_EQ(p, kSpineBase) << joint_name(j);
  }
  EXPECT_EQ(bones().size(), 24u);
  EXPECT_STREQ(joint_name(kHandTipR), "HandTipRight");
  EXPECT_THROW(joint_name(25), SkeletonError);
}

TEST(Skeleton, AzureMappingPicksTheNamedJoints) {
  Eigen::Matrix<double, kAzureJoints, 3, Eigen::RowMajor> a;
  for (int j = 0; j < kAzureJoints; ++j) a.row(j) << j, 10 * j, 100 * j;
  std::array<int, kAzureJoints> conf;
  conf.fill(3);
  conf[9] = 1;   // HANDTIP_LEFT low
  conf[26] = 0;  // HEAD none
  conf[4] = 1;   // CLAVICLE_LEFT low
  const Frame f = azure_to_kinect_v2(a, conf);
  EXPECT_EQ(f.position(kSpineBase, 0), 0);                    // PELVIS
  EXPECT_EQ(f.position(kNeck, 0), 3);                         // NECK
  EXPECT_EQ(f.position(kHead, 0), 26);                        // HEAD
  EXPECT_EQ(f.position(kWristR, 0), 14);                      // WRIST_RIGHT
  EXPECT_EQ(f.position(kFootL, 0), 21);                       // FOOT_LEFT
  EXPECT_EQ(f.position(kThumbR, 0), 17);                      // THUMB_RIGHT
  EXPECT_DOUBLE_EQ(f.position(kSpineShoulder, 1), 10 * 7.5);  // midpoint of clavicles 4 and 11
  EXPECT_EQ(f.tracking[kHandTipL], Tracking::kInferred);
  EXPECT_EQ(f.tracking[kHead], Tracking::kNotTracked);
  EXPECT_EQ(f.tracking[kSpineShoulder], Tracking::kInferred);
  EXPECT_EQ(f.tracking[kElbowL], Tracking::kTracked);
  // every Azure joint used at most once, face joints unused
  std::set<std::string> names;
  for (int j = 0; j < kJoints; ++j) names.insert(joint_name(j));
  EXPECT_EQ(names.size(), 25u);
}
