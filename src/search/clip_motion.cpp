// Motions rebuilt from feature arrays, for the rerank stage: a flat rig (a
// root and the clip's joints as its children) whose joints carry the clip's
// own rotations and authored Euler values, so PairScorer's rotation-based
// metrics see exactly the values they see on the loaded take.

#include <memory>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/search/search.h"

namespace motionsim {
namespace {

std::shared_ptr<const Skeleton> flat_rig(const ClipView& clip) {
  std::vector<JointDesc> joints(1);
  joints[0].name = "search_root";
  for (int q = 0; q < clip.joint_count; ++q) {
    JointDesc joint;
    joint.name =
        q < static_cast<int>(clip.rig_joint_names.size()) && !clip.rig_joint_names[q].empty()
            ? clip.rig_joint_names[q]
            : "joint" + std::to_string(q);
    if (joint.name == joints[0].name) joint.name += "_";
    joint.parent = 0;
    if (q < static_cast<int>(clip.euler_orders.size())) joint.euler_order = clip.euler_orders[q];
    joints.push_back(std::move(joint));
  }
  return std::make_shared<const Skeleton>(std::move(joints), std::string(clip.source_path));
}

// Copies clip frame `from` into motion frame `to`.
void copy_frame(const ClipView& clip, int from, Motion& motion, int to) {
  for (int q = 0; q < clip.joint_count; ++q) {
    const std::size_t sample = static_cast<std::size_t>(from) * clip.joint_count + q;
    const double* r = &clip.rotations[sample * 4];
    motion.rotation(to, q + 1) = Eigen::Quaterniond(r[0], r[1], r[2], r[3]);
    if (clip.has_euler()) {
      const double* e = &clip.euler_deg[sample * 3];
      motion.euler(to, q + 1).xyz_deg = Eigen::Vector3d(e[0], e[1], e[2]);
    }
  }
}

}  // namespace

Motion clip_motion(const ClipView& clip) {
  Motion motion(flat_rig(clip), clip.fps, clip.frame_count, clip.has_euler());
  for (int f = 0; f < clip.frame_count; ++f) copy_frame(clip, f, motion, f);
  return motion;
}

Motion aligned_clip_motion(const ClipView& library_clip, std::span<const int> input_frame_of_target,
                           double fps) {
  Motion motion(flat_rig(library_clip), fps, static_cast<int>(input_frame_of_target.size()),
                library_clip.has_euler());
  for (std::size_t j = 0; j < input_frame_of_target.size(); ++j) {
    const int i = input_frame_of_target[j];
    if (i < 0 || i >= library_clip.frame_count)
      throw_invalid_argument("alignment refers to a frame the clip does not have");
    copy_frame(library_clip, i, motion, static_cast<int>(j));
  }
  return motion;
}

}  // namespace motionsim
