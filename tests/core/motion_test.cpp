#include "motionsim/core/motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

std::shared_ptr<const Skeleton> two_joint_skeleton() {
  std::vector<JointDesc> joints(2);
  joints[0].name = "Hips";
  joints[1].name = "Spine";
  joints[1].parent = 0;
  joints[1].rest_offset = Eigen::Vector3d(0, 10, 0);
  joints[1].pre_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  return std::make_shared<const Skeleton>(std::move(joints));
}

TEST(Skeleton, RejectsBadHierarchies) {
  std::vector<JointDesc> joints(2);
  joints[0].name = "a";
  joints[1].name = "a";
  joints[1].parent = 0;
  EXPECT_THROW(Skeleton{joints}, Error);  // duplicate name
  joints[1].name = "b";
  joints[1].parent = 1;
  EXPECT_THROW(Skeleton{joints}, Error);  // parent after child
  joints[1].parent = 0;
  joints[1].rest_offset = Eigen::Vector3d(NAN, 0, 0);
  EXPECT_THROW(Skeleton{joints}, Error);  // NaN offset
  EXPECT_THROW(Skeleton{std::vector<JointDesc>{}}, Error);
}

TEST(Motion, StartsAtRestPose) {
  const Motion motion(two_joint_skeleton(), 120.0, 5, true);
  EXPECT_EQ(motion.frame_count(), 5);
  EXPECT_EQ(motion.joint_count(), 2);
  EXPECT_DOUBLE_EQ(motion.duration_s(), 4.0 / 120.0);
  EXPECT_TRUE(motion.translation(3, 1).isApprox(Eigen::Vector3d(0, 10, 0)));
  // The rest rotation of a joint is its pre-rotation.
  EXPECT_TRUE(motion.rotation(3, 1).isApprox(motion.skeleton().pre_rotations()[1]));
}

TEST(Motion, SetEulerAppliesPreRotation) {
  Motion motion(two_joint_skeleton(), 30.0, 2, true);
  EulerAngles angles;
  angles.xyz_deg = Eigen::Vector3d(0, 0, 90);
  motion.set_euler(1, 1, angles);
  const Eigen::Quaterniond expected =
      motion.skeleton().pre_rotations()[1] *
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(motion.rotation(1, 1).isApprox(expected, 1e-12));
}

TEST(Motion, PostRotationIsAppliedInverseAfterTheAnimatedRotation) {
  // FBX: local rotation = PreRotation * R * PostRotation^-1. Pre: 0.5 rad
  // about X; post: 90 degrees about Y; animated: 90 about Z.
  std::vector<JointDesc> joints = two_joint_skeleton()->descs();
  joints[1].post_rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  const auto skeleton = std::make_shared<const Skeleton>(std::move(joints));
  Motion motion(skeleton, 30.0, 2, true);
  // Rest: pre * post^-1.
  const Eigen::Quaterniond pre(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond post_inverse(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(motion.rotation(0, 1).isApprox(pre * post_inverse, 1e-12));
  motion.set_euler(1, 1, EulerAngles{Eigen::Vector3d(0, 0, 90)});
  const Eigen::Quaterniond expected =
      pre * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())) *
      post_inverse;
  EXPECT_TRUE(motion.rotation(1, 1).isApprox(expected, 1e-12));
  // Decomposition removes both again.
  Motion derived = motion.clone();
  derived.derive_euler_from_rotations();
  EXPECT_LE((derived.euler(1, 1).xyz_deg - Eigen::Vector3d(0, 0, 90)).norm(), 1e-9);
  EXPECT_TRUE(skeleton->descs()[1].post_rotation.isApprox(skeleton->post_rotations()[1]));
}

TEST(Motion, DerivedEulerReproducesRotationsAndIsContinuous) {
  Motion motion(two_joint_skeleton(), 30.0, 40, true);
  // A Z curve sweeping from 0 to 390 degrees: decomposition alone would wrap.
  for (int f = 0; f < 40; ++f) {
    EulerAngles angles;
    angles.xyz_deg = Eigen::Vector3d(10.0, -20.0, f * 10.0);
    motion.set_euler(f, 1, angles);
  }
  Motion derived = motion.clone();
  derived.derive_euler_from_rotations();
  for (int f = 0; f < 40; ++f) {
    const Eigen::Quaterniond rebuilt =
        motion.skeleton().pre_rotations()[1] *
        euler_to_quaternion(derived.euler(f, 1), motion.skeleton().euler_orders()[1]);
    EXPECT_NEAR(std::abs(rebuilt.dot(motion.rotation(f, 1))), 1.0, 1e-12);
    EXPECT_NEAR(derived.euler(f, 1).xyz_deg.z(), f * 10.0, 1e-9) << "frame " << f;
  }
}

TEST(Motion, UnwrapRemovesFullTurnJumps) {
  Motion motion(two_joint_skeleton(), 30.0, 3, true);
  const double z[3] = {170.0, -175.0, -160.0};  // really 170, 185, 200
  for (int f = 0; f < 3; ++f) motion.euler(f, 0).xyz_deg = Eigen::Vector3d(0, 0, z[f]);
  motion.unwrap_euler_curves();
  EXPECT_DOUBLE_EQ(motion.euler(1, 0).xyz_deg.z(), 185.0);
  EXPECT_DOUBLE_EQ(motion.euler(2, 0).xyz_deg.z(), 200.0);
}

TEST(Motion, RefusesSizesBeyondTheLimitBeforeAllocating) {
  EXPECT_THROW(check_motion_size(1'000'000'000'000, 30, "huge.bvh"), Error);
  EXPECT_THROW(check_motion_size(0, 30, "empty.bvh"), Error);
  EXPECT_NO_THROW(check_motion_size(72'000, 60, "long.bvh"));
}

}  // namespace
}  // namespace motionsim
