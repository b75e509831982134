#include "motionsim/skeleton/posed_frames.h"

#include <algorithm>
#include <memory>

#include "motionsim/skeleton/forward_kinematics.h"
#include "skeleton/joint_topology.h"

namespace motionsim {

std::vector<Eigen::Vector3d> sample_posed_positions(const Motion& motion, int max_frames) {
  const int frames = motion.frame_count();
  const int joints = motion.joint_count();
  if (frames <= 0 || joints <= 0 || max_frames <= 0) return {};
  const int count = std::min(frames, max_frames);
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(count) * joints);
  for (int k = 0; k < count; ++k) {
    const int frame =
        count == 1 ? 0 : static_cast<int>(static_cast<long long>(k) * (frames - 1) / (count - 1));
    compute_global_positions(
        motion, frame,
        std::span<Eigen::Vector3d>(out.data() + static_cast<std::size_t>(k) * joints,
                                   static_cast<std::size_t>(joints)));
  }
  for (const Eigen::Vector3d& p : out) {
    if (!p.allFinite()) return {};
  }
  return out;
}

void attach_posed_frames(Motion& motion) {
  std::vector<Eigen::Vector3d> positions = sample_posed_positions(motion);
  if (positions.empty()) return;
  const Skeleton posed = motion.skeleton().with_posed_positions(positions);
  // The topology rule once, here, rather than at every resolution.
  TopologyJoints topology = detail::find_joints_by_topology(posed);
  motion.replace_skeleton(std::make_shared<const Skeleton>(
      motion.skeleton().with_posed_positions(std::move(positions), std::move(topology))));
}

}  // namespace motionsim
