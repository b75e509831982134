#include "motionsim/core/motion_subset.h"

#include <memory>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim {

Motion keep_joint_chains(const Motion& motion, std::span<const int> joints,
                         std::vector<int>* out_old_index) {
  const Skeleton& skeleton = motion.skeleton();
  const int count = skeleton.joint_count();
  std::vector<char> keep(static_cast<std::size_t>(count), 0);
  keep[0] = 1;  // the root
  for (int joint : joints) {
    if (joint < 0 || joint >= count) {
      throw_invalid_argument("joint index " + std::to_string(joint) + " out of range (" +
                             std::to_string(count) + " joints)");
    }
    for (int j = joint; j >= 0 && !keep[j]; j = skeleton.parent(j)) keep[j] = 1;
  }
  // Parents come before children, so the kept joints keep that order.
  const std::vector<JointDesc> all = skeleton.descs();
  std::vector<int> new_index(static_cast<std::size_t>(count), -1);
  std::vector<int> old_index;
  std::vector<JointDesc> kept;
  for (int j = 0; j < count; ++j) {
    if (!keep[j]) continue;
    new_index[j] = static_cast<int>(kept.size());
    old_index.push_back(j);
    JointDesc desc = all[j];
    desc.parent = desc.parent < 0 ? -1 : new_index[desc.parent];
    kept.push_back(std::move(desc));
  }
  // The posed frames and the topology rule's joints (what the joint
  // resolver reads) of the kept joints: the cut-down rig resolves as the
  // whole one did.
  Skeleton cut(std::move(kept), {});
  const int posed_frames = skeleton.posed_frame_count();
  if (posed_frames > 0) {
    std::vector<Eigen::Vector3d> posed;
    posed.reserve(static_cast<std::size_t>(posed_frames) * old_index.size());
    for (int k = 0; k < posed_frames; ++k) {
      for (const int j : old_index)
        posed.push_back(skeleton.posed_positions()[static_cast<std::size_t>(k) * count + j]);
    }
    std::optional<TopologyJoints> topology;
    if (const TopologyJoints* whole = skeleton.topology_joints()) {
      topology = *whole;
      for (int& j : topology->index) j = j < 0 ? -1 : new_index[j];
    }
    cut = cut.with_posed_positions(std::move(posed), std::move(topology));
  }
  Motion out(std::make_shared<const Skeleton>(std::move(cut)), motion.fps(), motion.frame_count(),
             motion.has_euler());
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (std::size_t k = 0; k < old_index.size(); ++k) {
      const int j = old_index[k];
      const int n = static_cast<int>(k);
      out.rotation(f, n) = motion.rotation(f, j);
      out.translation(f, n) = motion.translation(f, j);
      if (motion.has_euler()) out.euler(f, n) = motion.euler(f, j);
    }
  }
  if (out_old_index) *out_old_index = std::move(old_index);
  return out;
}

}  // namespace motionsim
