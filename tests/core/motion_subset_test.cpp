#include "motionsim/core/motion_subset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim {
namespace {

// Root, a spine with two arms and a head, and two legs: 9 joints.
std::shared_ptr<const Skeleton> branching_rig() {
  const auto joint = [](const char* name, int parent, Eigen::Vector3d offset, EulerOrder order) {
    JointDesc desc;
    desc.name = name;
    desc.parent = parent;
    desc.rest_offset = offset;
    desc.euler_order = order;
    desc.pre_rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * parent, Eigen::Vector3d::UnitZ()));
    return desc;
  };
  std::vector<JointDesc> joints = {
      joint("Hips", -1, {0, 90, 0}, EulerOrder::kZYX),
      joint("Spine", 0, {0, 10, 0}, EulerOrder::kZXY),
      joint("Head", 1, {0, 30, 0}, EulerOrder::kXYZ),
      joint("LeftArm", 1, {15, 25, 0}, EulerOrder::kXZY),
      joint("LeftForeArm", 3, {25, 0, 0}, EulerOrder::kYXZ),
      joint("RightArm", 1, {-15, 25, 0}, EulerOrder::kYZX),
      joint("LeftUpLeg", 0, {9, -5, 0}, EulerOrder::kZXY),
      joint("LeftLeg", 6, {0, -40, 0}, EulerOrder::kZXY),
      joint("RightUpLeg", 0, {-9, -5, 0}, EulerOrder::kZXY),
  };
  return std::make_shared<const Skeleton>(std::move(joints));
}

Motion moving_clip(int frames) {
  Motion motion(branching_rig(), 60.0, frames, true);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < motion.joint_count(); ++j) {
      EulerAngles angles;
      angles.xyz_deg =
          Eigen::Vector3d(20 * std::sin(0.1 * f + j), 35 * std::cos(0.07 * f - j), 10.0 * j);
      motion.set_euler(f, j, angles);
      motion.translation(f, j) += Eigen::Vector3d(0.01 * f, 0.0, 0.02 * j);
    }
  }
  return motion;
}

TEST(KeepJointChains, KeepsTheJointsTheirAncestorsAndTheRootInOrder) {
  const Motion full = moving_clip(20);
  std::vector<int> old_index;
  // LeftForeArm (4) and LeftLeg (7): chains 0-1-3-4 and 0-6-7.
  const Motion cut = keep_joint_chains(full, std::vector<int>{7, 4}, &old_index);
  EXPECT_EQ(old_index, (std::vector<int>{0, 1, 3, 4, 6, 7}));
  ASSERT_EQ(cut.joint_count(), 6);
  const std::vector<std::string> names = {"Hips",        "Spine",     "LeftArm",
                                          "LeftForeArm", "LeftUpLeg", "LeftLeg"};
  const std::vector<int> parents = {-1, 0, 1, 2, 0, 4};
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(cut.skeleton().name(k), names[k]);
    EXPECT_EQ(cut.skeleton().parent(k), parents[k]);
    const int j = old_index[k];
    EXPECT_EQ(cut.skeleton().rest_offsets()[k], full.skeleton().rest_offsets()[j]);
    EXPECT_EQ(cut.skeleton().euler_orders()[k], full.skeleton().euler_orders()[j]);
    EXPECT_EQ(cut.skeleton().pre_rotations()[k].coeffs(),
              full.skeleton().pre_rotations()[j].coeffs());
  }
  EXPECT_EQ(cut.fps(), full.fps());
  EXPECT_EQ(cut.frame_count(), full.frame_count());
  EXPECT_TRUE(cut.has_euler());
  // An empty list keeps the root alone.
  EXPECT_EQ(keep_joint_chains(full, std::vector<int>{}).joint_count(), 1);
}

TEST(KeepJointChains, EveryValueAndEveryPositionIsUnchangedBitForBit) {
  const Motion full = moving_clip(25);
  std::vector<int> old_index;
  const Motion cut = keep_joint_chains(full, std::vector<int>{4, 7, 5}, &old_index);
  for (int f = 0; f < full.frame_count(); ++f) {
    for (int k = 0; k < cut.joint_count(); ++k) {
      const int j = old_index[k];
      EXPECT_EQ(cut.rotation(f, k).coeffs(), full.rotation(f, j).coeffs());
      EXPECT_EQ(cut.translation(f, k), full.translation(f, j));
      EXPECT_EQ(cut.euler(f, k).xyz_deg, full.euler(f, j).xyz_deg);
    }
  }
  // Forward kinematics of the kept joints: the same doubles.
  // Kept: 0, 1, 3, 4, 5, 6, 7 (Head, 2, and RightUpLeg, 8, dropped).
  ASSERT_EQ(old_index, (std::vector<int>{0, 1, 3, 4, 5, 6, 7}));
  const std::vector<int> full_targets = {4, 7, 5}, cut_targets = {3, 6, 4};
  const std::size_t samples = static_cast<std::size_t>(full.frame_count()) * 3;
  std::vector<Eigen::Vector3d> relative_full(samples), relative_cut(samples), global_full(samples),
      global_cut(samples);
  compute_root_relative_positions(full, 0, full_targets, relative_full);
  compute_root_relative_positions(cut, 0, cut_targets, relative_cut);
  compute_global_joint_positions(full, full_targets, global_full);
  compute_global_joint_positions(cut, cut_targets, global_cut);
  EXPECT_EQ(relative_cut, relative_full);
  EXPECT_EQ(global_cut, global_full);
}

TEST(KeepJointChains, AJointOutOfRangeIsAUsageError) {
  const Motion full = moving_clip(3);
  try {
    keep_joint_chains(full, std::vector<int>{2, 9});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
  }
}

}  // namespace
}  // namespace motionsim
