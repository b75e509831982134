#pragma once
// What the scorer reads from one side of a pair: per selected joint, its
// rotation and authored Euler values at each frame, whatever holds them.
//
// A PoseTrack is a view: it copies no frames. Its samples live in
//  - a Motion (the selected joints of a loaded take, and its root: the
//    positions of the distance metrics come from the Motion's forward
//    kinematics), or
//  - flat arrays (a search clip's features: rotations w, x, y, z and Euler
//    degrees, frame-major), read through an optional frame map (an aligned
//    clip: track frame t is stored frame frames[t]) without copying them.
// Both read the very doubles their owner holds, so every series computed
// from a track equals the one computed from the owner, bit for bit. The
// owner (and the frame map) must outlive the track.

#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "motionsim/core/motion.h"

namespace motionsim {

class PoseTrack {
 public:
  // `joints` of `motion`, `root` the joint positions are relative to.
  // Throws Error(kIncompatible) for a joint or root out of range.
  PoseTrack(const Motion& motion, std::vector<int> joints, int root);

  // Samples in flat arrays of `stored_frames` x `joint_count`: `rotations`
  // (w, x, y, z per sample) and `euler_deg` (x, y, z per sample; empty when
  // there are none); the track is the stored frames. Throws
  // Error(kInvalidArgument) when an array's size does not match the counts.
  // Such a track has no rig: distance metrics that need positions refuse it
  // (PairScorer).
  static PoseTrack of_arrays(double fps, int stored_frames, int joint_count,
                             std::span<const double> rotations, std::span<const double> euler_deg);
  // The same arrays read through a frame map: track frame t is stored frame
  // frames[t] (an aligned clip). Throws Error(kInvalidArgument) "alignment
  // refers to a frame the clip does not have" for one outside [0, stored_frames).
  static PoseTrack of_mapped_arrays(double fps, int stored_frames, int joint_count,
                                    std::span<const double> rotations,
                                    std::span<const double> euler_deg, std::span<const int> frames);

  int frame_count() const { return frame_count_; }
  double fps() const { return fps_; }
  int joint_count() const { return static_cast<int>(columns_.size()); }
  bool has_euler() const { return euler_ != nullptr; }

  // Selected joint i (0-based in the selection) at track frame f, as stored
  // (unit or not).
  Eigen::Quaterniond rotation(int frame, int joint) const {
    const double* q = rotations_ + sample(frame, joint) * 4;
    return Eigen::Quaterniond(q[w_], q[xyz_], q[xyz_ + 1], q[xyz_ + 2]);
  }
  // The authored Euler values of that sample (degrees); has_euler() only.
  Eigen::Vector3d euler_deg(int frame, int joint) const {
    const double* e = euler_ + sample(frame, joint) * 3;
    return Eigen::Vector3d(e[0], e[1], e[2]);
  }

  // The Motion and its joints and root, for forward kinematics; null and
  // empty for a track of arrays.
  const Motion* motion() const { return motion_; }
  std::span<const int> motion_joints() const { return motion_joints_; }
  int root() const { return root_; }

  // Whether both tracks read the same samples: the same storage, frame map,
  // joints and root (what a ScoringClip of one track may serve).
  bool same_samples(const PoseTrack& other) const;

 private:
  PoseTrack() = default;
  // Sample index in the owner's storage of selected joint i at track frame f.
  std::size_t sample(int frame, int joint) const {
    const std::size_t stored =
        frames_ ? static_cast<std::size_t>(frames_[frame]) : static_cast<std::size_t>(frame);
    return stored * stride_ + columns_[static_cast<std::size_t>(joint)];
  }

  const Motion* motion_ = nullptr;
  std::vector<int> motion_joints_;
  int root_ = -1;
  double fps_ = 0.0;
  int frame_count_ = 0;
  // Samples: sample s's rotation at rotations_[4 s] (w at offset w_, x, y, z
  // from offset xyz_), its Euler values at euler_[3 s]; s = stored frame x
  // stride_ + columns_[joint].
  const double* rotations_ = nullptr;
  const double* euler_ = nullptr;
  int w_ = 0;
  int xyz_ = 1;
  std::size_t stride_ = 0;
  std::vector<std::size_t> columns_;
  const int* frames_ = nullptr;
};

}  // namespace motionsim
