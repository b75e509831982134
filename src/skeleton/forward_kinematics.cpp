#include "motionsim/skeleton/forward_kinematics.h"

#include <cassert>
#include <vector>

namespace motionsim {
namespace {

Eigen::Isometry3d local_transform(const Motion& motion, int frame, int joint) {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  local.translate(motion.translation(frame, joint));
  local.rotate(motion.rotation(frame, joint).normalized());
  return local;
}

// Joints needed to reach `targets` (the targets and all their ancestors),
// in parent-before-child order.
std::vector<char> needed_joints(const Skeleton& skeleton, std::span<const int> targets) {
  std::vector<char> needed(static_cast<std::size_t>(skeleton.joint_count()), 0);
  for (int joint : targets) {
    for (int j = joint; j >= 0 && !needed[j]; j = skeleton.parent(j)) needed[j] = 1;
  }
  return needed;
}

}  // namespace

void compute_global_transforms(const Motion& motion, int frame,
                               std::span<Eigen::Isometry3d> out_global) {
  const Skeleton& skeleton = motion.skeleton();
  assert(out_global.size() == static_cast<std::size_t>(skeleton.joint_count()));
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const int parent = skeleton.parent(j);
    const Eigen::Isometry3d local = local_transform(motion, frame, j);
    out_global[j] = parent < 0 ? local : out_global[parent] * local;
  }
}

void compute_global_positions(const Motion& motion, int frame,
                              std::span<Eigen::Vector3d> out_positions) {
  std::vector<Eigen::Isometry3d> global(static_cast<std::size_t>(motion.joint_count()));
  compute_global_transforms(motion, frame, global);
  for (int j = 0; j < motion.joint_count(); ++j) out_positions[j] = global[j].translation();
}

namespace {

// Walks every frame, solving only the joints in `needed`, and hands the
// frame's global transforms to `emit(frame, global)`.
template <typename Emit>
void walk_frames(const Motion& motion, const std::vector<char>& needed, Emit&& emit) {
  const Skeleton& skeleton = motion.skeleton();
  std::vector<Eigen::Isometry3d> global(static_cast<std::size_t>(skeleton.joint_count()));
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      if (!needed[j]) continue;
      const int parent = skeleton.parent(j);
      const Eigen::Isometry3d local = local_transform(motion, f, j);
      global[j] = parent < 0 ? local : global[parent] * local;
    }
    emit(f, global);
  }
}

}  // namespace

void compute_root_relative_positions(const Motion& motion, int root, std::span<const int> joints,
                                     std::span<Eigen::Vector3d> out_positions) {
  const std::size_t k = joints.size();
  assert(out_positions.size() == k * static_cast<std::size_t>(motion.frame_count()));
  std::vector<int> targets(joints.begin(), joints.end());
  targets.push_back(root);
  walk_frames(motion, needed_joints(motion.skeleton(), targets),
              [&](int f, const std::vector<Eigen::Isometry3d>& global) {
                const Eigen::Isometry3d root_inverse = global[root].inverse();
                for (std::size_t i = 0; i < k; ++i) {
                  out_positions[static_cast<std::size_t>(f) * k + i] =
                      root_inverse * global[joints[i]].translation();
                }
              });
}

void compute_global_joint_positions(const Motion& motion, std::span<const int> joints,
                                    std::span<Eigen::Vector3d> out_positions) {
  const std::size_t k = joints.size();
  assert(out_positions.size() == k * static_cast<std::size_t>(motion.frame_count()));
  walk_frames(motion, needed_joints(motion.skeleton(), joints),
              [&](int f, const std::vector<Eigen::Isometry3d>& global) {
                for (std::size_t i = 0; i < k; ++i) {
                  out_positions[static_cast<std::size_t>(f) * k + i] =
                      global[joints[i]].translation();
                }
              });
}

}  // namespace motionsim
