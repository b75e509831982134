#include "motionsim/synth/human_skeleton.h"

#include <gtest/gtest.h>

#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {
namespace {

TEST(HumanSkeleton, HasTheTwentyOneViconNamedJointsInEnumOrder) {
  const auto skeleton = make_human_skeleton();
  // The list of the brief (issue 6), in the order of HumanJoint.
  const std::vector<std::string> expected = {
      "Hips",      "Spine",       "Spine1",      "Neck",          "Head",        "LeftShoulder",
      "LeftArm",   "LeftForeArm", "LeftHand",    "RightShoulder", "RightArm",    "RightForeArm",
      "RightHand", "LeftUpLeg",   "LeftLeg",     "LeftFoot",      "LeftToeBase", "RightUpLeg",
      "RightLeg",  "RightFoot",   "RightToeBase"};
  ASSERT_EQ(skeleton->joint_count(), kHumanJointCount);
  for (int j = 0; j < kHumanJointCount; ++j) EXPECT_EQ(skeleton->name(j), expected[j]) << j;
  EXPECT_EQ(skeleton->find("RightForeArm").value(), static_cast<int>(HumanJoint::kRightForeArm));
  EXPECT_EQ(skeleton->parent(static_cast<int>(HumanJoint::kRightArm)),
            static_cast<int>(HumanJoint::kRightShoulder));
  EXPECT_EQ(skeleton->parent(static_cast<int>(HumanJoint::kLeftUpLeg)),
            static_cast<int>(HumanJoint::kHips));
}

TEST(HumanSkeleton, DefaultJointMapFindsAllNinePaperJoints) {
  const auto skeleton = make_human_skeleton();
  const JointMap map = resolve_joint_map(*skeleton);
  // Vicon naming: the clavicle "LeftShoulder" is not the shoulder, "LeftArm" is.
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kRoot)), "Hips");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kLShoulder)), "LeftArm");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kLElbow)), "LeftForeArm");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kLHip)), "LeftUpLeg");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kLKnee)), "LeftLeg");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kRShoulder)), "RightArm");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kRElbow)), "RightForeArm");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kRHip)), "RightUpLeg");
  EXPECT_EQ(skeleton->name(map.at(PaperJoint::kRKnee)), "RightLeg");
}

TEST(HumanSkeleton, ChannelsOrdersAndEndSites) {
  const auto skeleton = make_human_skeleton();
  const std::vector<Channel> root = {Channel::kXposition, Channel::kYposition, Channel::kZposition,
                                     Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
  const std::vector<Channel> rotation = {Channel::kZrotation, Channel::kXrotation,
                                         Channel::kYrotation};
  // The elbows as on the BCU rig (FBX eEulerYZX): R = Rx Rz Ry.
  const std::vector<Channel> elbow = {Channel::kXrotation, Channel::kZrotation,
                                      Channel::kYrotation};
  int end_sites = 0;
  for (int j = 0; j < skeleton->joint_count(); ++j) {
    const bool is_elbow = skeleton->name(j) == "LeftForeArm" || skeleton->name(j) == "RightForeArm";
    EXPECT_EQ(skeleton->euler_orders()[j], is_elbow ? EulerOrder::kXZY : EulerOrder::kZXY)
        << skeleton->name(j);
    const auto channels = skeleton->channels(j);
    const std::vector<Channel> actual(channels.begin(), channels.end());
    EXPECT_EQ(actual, j == 0 ? root : is_elbow ? elbow : rotation) << skeleton->name(j);
    if (skeleton->end_sites()[j]) ++end_sites;
  }
  // Head, two hands, two toes.
  EXPECT_EQ(end_sites, 5);
  EXPECT_TRUE(skeleton->end_sites()[static_cast<int>(HumanJoint::kHead)].has_value());
  EXPECT_TRUE(skeleton->end_sites()[static_cast<int>(HumanJoint::kRightToeBase)].has_value());
}

TEST(HumanSkeleton, RestPoseStandsOnTheFloorWithLeftSideTowardsPlusX) {
  const auto skeleton = make_human_skeleton();
  Motion motion(skeleton, 120.0, 1, true);
  motion.translation(0, 0) = Eigen::Vector3d(0, kHumanStandingHipHeightCm, 0);
  std::vector<Eigen::Vector3d> positions(kHumanJointCount);
  compute_global_positions(motion, 0, positions);
  // 94 - hip drop 3 - thigh 43 - shin 42 - ankle 6 = 0: the ball of each foot on the floor.
  EXPECT_NEAR(positions[static_cast<int>(HumanJoint::kLeftToeBase)].y(), 0.0, 1e-12);
  EXPECT_NEAR(positions[static_cast<int>(HumanJoint::kRightToeBase)].y(), 0.0, 1e-12);
  // T-pose: clavicle 3 + 15, upper arm 28, forearm 25 along +X for the left hand.
  EXPECT_NEAR(positions[static_cast<int>(HumanJoint::kLeftHand)].x(), 71.0, 1e-12);
  EXPECT_NEAR(positions[static_cast<int>(HumanJoint::kRightHand)].x(), -71.0, 1e-12);
  // Toes point forward (+Z), the face's direction.
  EXPECT_GT(positions[static_cast<int>(HumanJoint::kLeftToeBase)].z(), 0.0);
}

}  // namespace
}  // namespace motionsim
