#include "motionsim/skeleton/forward_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motionsim {
namespace {

// Root at the origin, a 10-unit bone along +Y to "elbow", another 5 units
// along +Y to "hand".
Motion two_bone_chain(int frames) {
  std::vector<JointDesc> joints(3);
  joints[0].name = "root";
  joints[1].name = "elbow";
  joints[1].parent = 0;
  joints[1].rest_offset = Eigen::Vector3d(0, 10, 0);
  joints[2].name = "hand";
  joints[2].parent = 1;
  joints[2].rest_offset = Eigen::Vector3d(0, 5, 0);
  return Motion(std::make_shared<const Skeleton>(std::move(joints)), 30.0, frames, false);
}

Eigen::Quaterniond about(double deg, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, axis));
}

TEST(ForwardKinematics, RestPoseStacksOffsets) {
  const Motion motion = two_bone_chain(1);
  std::vector<Eigen::Vector3d> positions(3);
  compute_global_positions(motion, 0, positions);
  EXPECT_TRUE(positions[1].isApprox(Eigen::Vector3d(0, 10, 0)));
  EXPECT_TRUE(positions[2].isApprox(Eigen::Vector3d(0, 15, 0)));
}

TEST(ForwardKinematics, QuarterTurnsBendTheChain) {
  Motion motion = two_bone_chain(1);
  // Root turned 90 degrees about Z: the first bone points along -X
  // (Rz(90) maps +Y to -X). The elbow bends a further 90 about Z: the second
  // bone points along -Y. Hand = (-10, 0, 0) + (0, -5, 0).
  motion.rotation(0, 0) = about(90, Eigen::Vector3d::UnitZ());
  motion.rotation(0, 1) = about(90, Eigen::Vector3d::UnitZ());
  motion.translation(0, 0) = Eigen::Vector3d(1, 2, 3);
  std::vector<Eigen::Vector3d> positions(3);
  compute_global_positions(motion, 0, positions);
  EXPECT_TRUE(positions[1].isApprox(Eigen::Vector3d(1 - 10, 2, 3), 1e-12));
  EXPECT_TRUE(positions[2].isApprox(Eigen::Vector3d(1 - 10, 2 - 5, 3), 1e-12));
}

TEST(ForwardKinematics, RootRelativePositionsUndoTheRootTransform) {
  Motion motion = two_bone_chain(2);
  // Frame 1 moves and turns the whole body; positions relative to the root
  // (eq. 2: t(H^-1 G_j)) must not change.
  motion.rotation(1, 0) = about(37, Eigen::Vector3d(1, 2, 3).normalized());
  motion.translation(1, 0) = Eigen::Vector3d(100, -4, 7);
  motion.rotation(0, 1) = motion.rotation(1, 1) = about(30, Eigen::Vector3d::UnitX());
  const int joints[] = {1, 2};
  std::vector<Eigen::Vector3d> relative(4);
  compute_root_relative_positions(motion, 0, joints, relative);
  EXPECT_TRUE(relative[0].isApprox(relative[2], 1e-12));
  EXPECT_TRUE(relative[1].isApprox(relative[3], 1e-12));
  // Hand relative to root: elbow at (0,10,0) then 5 along Rx(30)*Y = (0, cos30, sin30).
  EXPECT_TRUE(relative[1].isApprox(
      Eigen::Vector3d(0, 10 + 5 * std::cos(M_PI / 6), 5 * std::sin(M_PI / 6)), 1e-12));
}

TEST(ForwardKinematics, SubsetPositionsMatchFullSolve) {
  Motion motion = two_bone_chain(3);
  for (int f = 0; f < 3; ++f) {
    motion.rotation(f, 0) = about(10.0 * f, Eigen::Vector3d::UnitY());
    motion.rotation(f, 1) = about(-20.0 * f, Eigen::Vector3d::UnitZ());
  }
  const int joints[] = {2};
  std::vector<Eigen::Vector3d> subset(3);
  compute_global_joint_positions(motion, joints, subset);
  for (int f = 0; f < 3; ++f) {
    std::vector<Eigen::Vector3d> all(3);
    compute_global_positions(motion, f, all);
    EXPECT_TRUE(subset[f].isApprox(all[2], 1e-12));
  }
}

}  // namespace
}  // namespace motionsim
