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
    const std::size_t s = sample(frame, joint);
    if (quaternions_) return quaternions_[s];
    const double* q = wxyz_ + s * 4;
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  // The authored Euler values of that sample (degrees); has_euler() only.
  Eigen::Vector3d euler_deg(int frame, int joint) const {
    const double* e = euler_ + sample(frame, joint) * 3;
    return Eigen::Vector3d(e[0], e[1], e[2]);
  }
  // visit(f, q) for every track frame f of selected joint i, q its rotation
  // as rotation(f, i) gives it: what the series loops walk. A Motion's
  // quaternions are passed as they lie in its buffer. Arrays are converted a
  // block of frames at a time into Eigen's coefficient order first: a
  // quaternion built from four values and read at once as vectors would
  // stall the processor's store forwarding on every sample.
  template <class Visit>
  void for_each_rotation(int joint, Visit&& visit) const {
    if (!quaternions_) return for_each_array_rotation(joint, visit);
    // A Motion's buffer, in frame order (a Motion track has no frame map).
    const Eigen::Quaterniond* q = quaternions_ + columns_[static_cast<std::size_t>(joint)];
    const int frames = frame_count_;
    const std::size_t stride = stride_;
    for (int f = 0; f < frames; ++f) visit(f, q[static_cast<std::size_t>(f) * stride]);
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
  template <class Visit>
  void for_each_array_rotation(int joint, Visit& visit) const {
    const std::size_t column = columns_[static_cast<std::size_t>(joint)];
    constexpr int kBlock = 64;
    Eigen::Quaterniond block[kBlock];
    for (int first = 0; first < frame_count_; first += kBlock) {
      const int count = frame_count_ - first < kBlock ? frame_count_ - first : kBlock;
      for (int k = 0; k < count; ++k) {
        const double* q = wxyz_ + (stored_frame(first + k) * stride_ + column) * 4;
        block[k] = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
      }
      for (int k = 0; k < count; ++k) visit(first + k, block[k]);
    }
  }
  // Sample index in the owner's storage of selected joint i at track frame f.
  std::size_t stored_frame(int frame) const {
    return frames_ ? static_cast<std::size_t>(frames_[frame]) : static_cast<std::size_t>(frame);
  }
  std::size_t sample(int frame, int joint) const {
    return stored_frame(frame) * stride_ + columns_[static_cast<std::size_t>(joint)];
  }

  const Motion* motion_ = nullptr;
  std::vector<int> motion_joints_;
  int root_ = -1;
  double fps_ = 0.0;
  int frame_count_ = 0;
  // Samples: sample s's rotation is quaternions_[s] (a Motion's buffer) or
  // wxyz_[4 s ...] (w, x, y, z arrays), its Euler values euler_[3 s ...];
  // s = stored frame x stride_ + columns_[joint].
  const Eigen::Quaterniond* quaternions_ = nullptr;
  const double* wxyz_ = nullptr;
  const double* euler_ = nullptr;
  std::size_t stride_ = 0;
  std::vector<std::size_t> columns_;
  const int* frames_ = nullptr;
};

}  // namespace motionsim
