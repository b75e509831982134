#include "motionsim/core/motion.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "motionsim/core/error.h"

namespace motionsim {

void check_motion_size(std::int64_t frame_count, std::int64_t joint_count,
                       const std::string& path) {
  if (frame_count <= 0) throw_corrupt_input(path, 0, "motion has no frames");
  if (joint_count <= 0) throw_corrupt_input(path, 0, "motion has no joints");
  if (frame_count > kMaxMotionSamples / joint_count) {
    throw_resource_limit(path, "motion of " + std::to_string(frame_count) + " frames x " +
                                   std::to_string(joint_count) + " joints exceeds the limit of " +
                                   std::to_string(kMaxMotionSamples) + " joint samples");
  }
}

Motion::Motion(std::shared_ptr<const Skeleton> skeleton, double fps, int frame_count,
               bool has_euler)
    : skeleton_(std::move(skeleton)), fps_(fps), frame_count_(frame_count) {
  assert(skeleton_ != nullptr);
  joint_count_ = skeleton_->joint_count();
  check_motion_size(frame_count_, joint_count_, {});
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw_corrupt_input({}, 0, "frame rate must be positive");
  const std::size_t samples = index(frame_count_, 0);
  rotations_.assign(samples, Eigen::Quaterniond::Identity());
  translations_.resize(samples);
  std::vector<Eigen::Quaterniond> rest_rotation(static_cast<std::size_t>(joint_count_));
  for (int j = 0; j < joint_count_; ++j)
    rest_rotation[j] = skeleton_->local_rotation(j, EulerAngles{});
  for (int f = 0; f < frame_count_; ++f) {
    for (int j = 0; j < joint_count_; ++j) {
      translations_[index(f, j)] = skeleton_->rest_offsets()[j];
      rotations_[index(f, j)] = rest_rotation[j];
    }
  }
  if (has_euler) euler_.assign(samples, EulerAngles{});
}

void Motion::replace_skeleton(std::shared_ptr<const Skeleton> skeleton) {
  const bool same =
      skeleton && skeleton->joint_count() == skeleton_->joint_count() &&
      std::equal(skeleton->names().begin(), skeleton->names().end(), skeleton_->names().begin()) &&
      std::equal(skeleton->parents().begin(), skeleton->parents().end(),
                 skeleton_->parents().begin());
  if (!same) throw_invalid_argument("replace_skeleton: not the motion's rig");
  skeleton_ = std::move(skeleton);
}

void Motion::set_euler(int frame, int joint, const EulerAngles& angles) {
  assert(has_euler());
  euler_[index(frame, joint)] = angles;
  rotations_[index(frame, joint)] = skeleton_->local_rotation(joint, angles);
}

void Motion::derive_euler_from_rotations() {
  if (euler_.empty()) euler_.assign(rotations_.size(), EulerAngles{});
  for (int j = 0; j < joint_count_; ++j) {
    for (int f = 0; f < frame_count_; ++f) {
      const EulerAngles* previous = f > 0 ? &euler_[index(f - 1, j)] : nullptr;
      euler_[index(f, j)] = skeleton_->animated_euler(j, rotations_[index(f, j)], previous);
    }
  }
}

void Motion::unwrap_euler_curves() {
  for (int f = 1; f < frame_count_; ++f) {
    for (int j = 0; j < joint_count_; ++j) {
      euler_[index(f, j)] = unwrap_euler(euler_[index(f, j)], euler_[index(f - 1, j)]);
    }
  }
}

}  // namespace motionsim
