#pragma once
// A motion clip baked into contiguous per-quantity buffers.
//
// Every buffer is frame-major: the value of joint j at frame f is element
// f * joint_count() + j. Buffers are allocated once, in the constructor; no
// per-frame allocation happens anywhere after that.
//
// Semantics of the per-frame values of joint j:
//  - rotation(f, j): the joint's full local rotation relative to its parent,
//    pre- and post-rotation included (FBX: PreRotation * animated rotation *
//    PostRotation^-1).
//  - translation(f, j): the joint's local translation relative to its parent
//    (for the root: its position in the world). Joints without animated
//    translation hold their rest offset.
//  - euler(f, j): the authored Euler channel values (degrees);
//    rotation = pre_rotation * euler_to_quaternion(euler, order) *
//    post_rotation^-1 (Skeleton::local_rotation). BVH curves are unwrapped
//    along time; FBX curves are the authored values as they are.
//    Only present when has_euler().
// The global transform of joint j is
//   G_j = G_parent * Translation(translation(f, j)) * rotation(f, j).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "motionsim/core/skeleton.h"
#include "motionsim/rotation/euler.h"

namespace motionsim {

// Upper bound on frames x joints of one clip (about 3.5 GB of buffers).
// Loaders check what a file claims against it before allocating.
inline constexpr std::int64_t kMaxMotionSamples = std::int64_t{1} << 26;

// Throws Error(kCorruptInput) naming `path` for no frames or no joints and
// Error(kResourceLimit) when a clip of this size should not be held in
// memory.
void check_motion_size(std::int64_t frame_count, std::int64_t joint_count, const std::string& path);

class Motion {
 public:
  // Allocates all buffers for `frame_count` frames: rotations set to
  // identity, translations to the skeleton's rest offsets, Euler angles to 0.
  Motion(std::shared_ptr<const Skeleton> skeleton, double fps, int frame_count, bool has_euler);

  Motion(Motion&&) noexcept = default;
  Motion& operator=(Motion&&) noexcept = default;
  // Copies are explicit: they are large.
  Motion clone() const { return Motion(*this); }

  const Skeleton& skeleton() const { return *skeleton_; }
  const std::shared_ptr<const Skeleton>& skeleton_ptr() const { return skeleton_; }
  double fps() const { return fps_; }
  int frame_count() const { return frame_count_; }
  int joint_count() const { return joint_count_; }
  double duration_s() const { return frame_count_ > 1 ? (frame_count_ - 1) / fps_ : 0.0; }
  bool has_euler() const { return !euler_.empty(); }

  const Eigen::Quaterniond& rotation(int frame, int joint) const {
    return rotations_[index(frame, joint)];
  }
  Eigen::Quaterniond& rotation(int frame, int joint) { return rotations_[index(frame, joint)]; }
  const Eigen::Vector3d& translation(int frame, int joint) const {
    return translations_[index(frame, joint)];
  }
  Eigen::Vector3d& translation(int frame, int joint) { return translations_[index(frame, joint)]; }
  const EulerAngles& euler(int frame, int joint) const { return euler_[index(frame, joint)]; }
  EulerAngles& euler(int frame, int joint) { return euler_[index(frame, joint)]; }

  // One frame's values for all joints.
  std::span<const Eigen::Quaterniond> rotations(int frame) const {
    return {rotations_.data() + index(frame, 0), static_cast<std::size_t>(joint_count_)};
  }
  std::span<const Eigen::Vector3d> translations(int frame) const {
    return {translations_.data() + index(frame, 0), static_cast<std::size_t>(joint_count_)};
  }

  // Whole buffers, frame-major.
  std::span<const Eigen::Quaterniond> all_rotations() const { return rotations_; }
  std::span<const Eigen::Vector3d> all_translations() const { return translations_; }
  std::span<const EulerAngles> all_euler() const { return euler_; }

  // Sets euler(f, j) and rotation(f, j) together from authored angles.
  void set_euler(int frame, int joint, const EulerAngles& angles);

  // Recomputes every Euler value from the rotations (decomposition with the
  // joint's order after removing its pre- and post-rotation, unwrapped along
  // time), for motions whose source keeps only rotations.
  void derive_euler_from_rotations();

  // Makes Euler curves continuous: each angle shifted by multiples of 360
  // degrees to lie within 180 of the previous frame's.
  void unwrap_euler_curves();

  void set_fps(double fps) { fps_ = fps; }

  // Replaces the skeleton by `skeleton`, the same rig (joint names and
  // parents) carrying more (Skeleton::with_posed_positions); other motions
  // sharing the old skeleton are unaffected. Throws Error(kInvalidArgument) for
  // another rig.
  void replace_skeleton(std::shared_ptr<const Skeleton> skeleton);

 private:
  Motion(const Motion&) = default;
  std::size_t index(int frame, int joint) const {
    return static_cast<std::size_t>(frame) * static_cast<std::size_t>(joint_count_) +
           static_cast<std::size_t>(joint);
  }

  std::shared_ptr<const Skeleton> skeleton_;
  double fps_ = 0.0;
  int frame_count_ = 0;
  int joint_count_ = 0;
  std::vector<Eigen::Quaterniond> rotations_;
  std::vector<Eigen::Vector3d> translations_;
  std::vector<EulerAngles> euler_;
};

}  // namespace motionsim
