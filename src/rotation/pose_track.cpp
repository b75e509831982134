#include "motionsim/rotation/pose_track.h"

#include <string>

#include "motionsim/core/error.h"

namespace motionsim {

// A Motion's Euler buffer is read as flat doubles: an EulerAngles is its
// three values, with nothing between consecutive elements.
static_assert(sizeof(EulerAngles) == 3 * sizeof(double));

PoseTrack::PoseTrack(const Motion& motion, std::vector<int> joints, int root)
    : motion_(&motion), motion_joints_(std::move(joints)), root_(root) {
  const auto in_range = [&](int j) { return j >= 0 && j < motion.joint_count(); };
  if (!in_range(root_)) throw_incompatible("root joint index out of range");
  for (int j : motion_joints_) {
    if (!in_range(j)) {
      throw_incompatible("joint index " + std::to_string(j) + " out of range (" +
                         std::to_string(motion.joint_count()) + " joints)");
    }
  }
  fps_ = motion.fps();
  frame_count_ = motion.frame_count();
  quaternions_ = motion.all_rotations().data();
  if (!motion.all_euler().empty()) euler_ = motion.all_euler().data()->xyz_deg.data();
  stride_ = static_cast<std::size_t>(motion.joint_count());
  columns_.assign(motion_joints_.begin(), motion_joints_.end());
}

PoseTrack PoseTrack::of_arrays(double fps, int stored_frames, int joint_count,
                               std::span<const double> rotations,
                               std::span<const double> euler_deg) {
  if (stored_frames < 0 || joint_count < 0)
    throw_invalid_argument("a pose track of negative frame or joint count");
  const std::size_t samples =
      static_cast<std::size_t>(stored_frames) * static_cast<std::size_t>(joint_count);
  if (rotations.size() != samples * 4 || (!euler_deg.empty() && euler_deg.size() != samples * 3)) {
    throw_invalid_argument("pose track arrays of " + std::to_string(rotations.size()) + " and " +
                           std::to_string(euler_deg.size()) + " values for " +
                           std::to_string(stored_frames) + " frames x " +
                           std::to_string(joint_count) + " joints");
  }
  PoseTrack track;
  track.fps_ = fps;
  track.frame_count_ = stored_frames;
  track.wxyz_ = rotations.data();
  track.euler_ = euler_deg.empty() ? nullptr : euler_deg.data();
  track.stride_ = static_cast<std::size_t>(joint_count);
  track.columns_.resize(static_cast<std::size_t>(joint_count));
  for (int i = 0; i < joint_count; ++i) track.columns_[static_cast<std::size_t>(i)] = i;
  return track;
}

PoseTrack PoseTrack::of_mapped_arrays(double fps, int stored_frames, int joint_count,
                                      std::span<const double> rotations,
                                      std::span<const double> euler_deg,
                                      std::span<const int> frames) {
  for (int stored : frames) {
    if (stored < 0 || stored >= stored_frames)
      throw_invalid_argument("alignment refers to a frame the clip does not have");
  }
  PoseTrack track = of_arrays(fps, stored_frames, joint_count, rotations, euler_deg);
  track.frame_count_ = static_cast<int>(frames.size());
  track.frames_ = frames.data();
  return track;
}

bool PoseTrack::same_samples(const PoseTrack& other) const {
  return quaternions_ == other.quaternions_ && wxyz_ == other.wxyz_ && euler_ == other.euler_ &&
         frames_ == other.frames_ && frame_count_ == other.frame_count_ &&
         stride_ == other.stride_ && columns_ == other.columns_ && root_ == other.root_;
}

}  // namespace motionsim
