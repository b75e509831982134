#include "motionsim/search/clip_features.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim {
namespace {

TEST(ClipFeatures, HoldsTheMotionsOwnValuesForThePaperJoints) {
  const Motion motion = testing::walking_clip(50);
  const ClipFeatures features = extract_clip_features(motion, "/data/lib/Walk_07.bvh");
  EXPECT_EQ(features.name, "Walk_07");
  EXPECT_EQ(features.source_path, "/data/lib/Walk_07.bvh");
  EXPECT_EQ(features.fps, 120.0);
  EXPECT_EQ(features.frame_count, 50);
  ASSERT_EQ(features.joint_count(), 8);
  // The paper's order: lshoulder, lelbow, lhip, lknee, rshoulder, relbow, rhip, rknee.
  EXPECT_EQ(features.joint_labels[0], "lshoulder");
  EXPECT_EQ(features.rig_joint_names[0], "LeftArm");
  EXPECT_EQ(features.rig_joint_names[3], "LeftLeg");
  EXPECT_EQ(features.rig_joint_names[7], "RightLeg");

  const JointSubset subset = select_joints(motion.skeleton(), {});
  std::vector<Eigen::Vector3d> positions(static_cast<std::size_t>(50) * 8);
  compute_root_relative_positions(motion, subset.root, subset.index, positions);
  for (int f = 0; f < 50; ++f) {
    for (int j = 0; j < 8; ++j) {
      const std::size_t s = static_cast<std::size_t>(f) * 8 + j;
      const Eigen::Quaterniond& q = motion.rotation(f, subset.index[j]);
      const double* r = &features.rotations[s * 4];
      // Equal up to an exact sign: |q . r| is |q|^2 and each component matches.
      const double sign = r[0] == q.w() ? 1.0 : -1.0;
      EXPECT_EQ(r[0], sign * q.w());
      EXPECT_EQ(r[1], sign * q.x());
      EXPECT_EQ(r[2], sign * q.y());
      EXPECT_EQ(r[3], sign * q.z());
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(features.euler_deg[s * 3 + k], motion.euler(f, subset.index[j]).xyz_deg[k]);
        EXPECT_EQ(features.positions[s * 3 + k], positions[s][k]);
      }
    }
  }
}

TEST(ClipFeatures, PutsEachJointInTheHemisphereOfItsMean) {
  Motion motion = testing::walking_clip(40);
  // Flip the stored sign of every other frame: the same rotations.
  for (int f = 1; f < motion.frame_count(); f += 2) {
    for (int j = 0; j < motion.joint_count(); ++j) motion.rotation(f, j).coeffs() *= -1.0;
  }
  const ClipFeatures features = extract_clip_features(motion, "flipped.bvh");
  for (int j = 0; j < 8; ++j) {
    for (int f = 1; f < 40; ++f) {
      const double* previous = &features.rotations[(static_cast<std::size_t>(f - 1) * 8 + j) * 4];
      const double* current = &features.rotations[(static_cast<std::size_t>(f) * 8 + j) * 4];
      double dot = 0.0;
      for (int k = 0; k < 4; ++k) dot += previous[k] * current[k];
      // The clip's swings are well under 180 degrees, so one hemisphere keeps neighbours close.
      EXPECT_GT(dot, 0.0) << "joint " << j << " frame " << f;
    }
  }
}

TEST(ClipFeatures, SelectsOtherJointsAndRefusesMissingOnesNamingTheFile) {
  const Motion motion = testing::walking_clip(10);
  const ClipFeatures two =
      extract_clip_features(motion, "two.bvh", JointSelection{"lknee,RightForeArm"});
  ASSERT_EQ(two.joint_count(), 2);
  EXPECT_EQ(two.rig_joint_names[0], "LeftLeg");
  EXPECT_EQ(two.rig_joint_names[1], "RightForeArm");
  EXPECT_EQ(two.rotations.size(), 10u * 2 * 4);
  try {
    extract_clip_features(motion, "rig.bvh", JointSelection{"Spine"});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rig.bvh"), std::string::npos) << e.what();
  }
}

TEST(ClipFeatures, ViewSharesTheArrays) {
  const ClipFeatures features = extract_clip_features(testing::walking_clip(12), "a/b/Jog_01.bvh");
  const ClipView view = features.view();
  EXPECT_EQ(view.name, "Jog_01");
  EXPECT_EQ(view.frame_count, 12);
  EXPECT_EQ(view.joint_count, 8);
  EXPECT_EQ(view.rotations.data(), features.rotations.data());
  EXPECT_EQ(view.positions.size(), 12u * 8 * 3);
  EXPECT_TRUE(view.has_euler());
}

}  // namespace
}  // namespace motionsim
