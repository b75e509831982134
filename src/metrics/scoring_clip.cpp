#include "motionsim/metrics/scoring_clip.h"

#include <algorithm>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim {

std::vector<Eigen::Quaterniond> gather_unit_rotations(const PoseTrack& track) {
  const auto joints = static_cast<std::size_t>(track.joint_count());
  std::vector<Eigen::Quaterniond> out(static_cast<std::size_t>(track.frame_count()) * joints);
  for (std::size_t i = 0; i < joints; ++i) {
    track.for_each_rotation(static_cast<int>(i), [&](int f, const Eigen::Quaterniond& q) {
      out[static_cast<std::size_t>(f) * joints + i] = q.normalized();
    });
  }
  return out;
}

void check_positions(const PoseTrack& track, DistanceKind kind) {
  if (kind == DistanceKind::kAngular || track.motion()) return;
  throw_incompatible("the " + Metric::distance(kind).name() +
                     " distance needs joint positions (forward kinematics of a rig), which a "
                     "clip of feature arrays does not have");
}

ScoringClip::ScoringClip(const Motion& motion, std::vector<int> joints, int root,
                         std::span<const Metric> metrics)
    : ScoringClip(PoseTrack(motion, std::move(joints), root), metrics) {}

ScoringClip::ScoringClip(PoseTrack track, std::span<const Metric> metrics)
    : track_(std::move(track)) {
  const auto joints = static_cast<std::size_t>(track_.joint_count());
  std::array<bool, 5> wants_orders{};
  std::array<bool, 5> wants_runs{};  // Kendall: the runs of ties too
  bool angular = false, relative = false, global = false;
  for (const Metric& metric : metrics) {
    if (metric.is_correlation()) {
      has_series_[index(metric.parameterisation())] = true;
      if (metric.method() != CorrelationMethod::kPearson)
        wants_orders[index(metric.parameterisation())] = true;
      if (metric.method() == CorrelationMethod::kKendall)
        wants_runs[index(metric.parameterisation())] = true;
      continue;
    }
    check_positions(track_, metric.distance_kind());
    switch (metric.distance_kind()) {
      case DistanceKind::kAngular:
        angular = true;
        break;
      case DistanceKind::kPosition:
      case DistanceKind::kVelocity:
        relative = true;
        break;
      case DistanceKind::kPointCloud:
        global = true;
        break;
    }
  }
  if (has_series_[index(Parameterisation::kQuaternion)] ||
      has_series_[index(Parameterisation::kLogmap)]) {
    own_axes_ = hemisphere_axes(track_);
  }
  for (Parameterisation p : kAllParameterisations) {
    const std::size_t k = index(p);
    if (!has_series_[k]) continue;
    // extract_series, with the axes found once for both hemisphere parameterisations.
    const int dims = parameterisation_dims(p);
    series_[k].resize(track_.frame_count(), static_cast<Eigen::Index>(joints) * dims);
    for (std::size_t i = 0; i < joints; ++i) {
      const Eigen::Vector4d axis = own_axes_.empty() ? Eigen::Vector4d::Zero() : own_axes_[i];
      write_joint_series(track_, static_cast<int>(i), p, axis, series_[k],
                         static_cast<Eigen::Index>(i) * dims);
    }
    const auto rows = static_cast<std::size_t>(series_[k].rows());
    ranked_[k].reserve(static_cast<std::size_t>(series_[k].cols()));
    for (Eigen::Index c = 0; c < series_[k].cols(); ++c) {
      ranked_[k].push_back(
          rank_series({series_[k].col(c).data(), rows}, wants_orders[k], wants_runs[k]));
    }
    has_orders_[k] = wants_orders[k];
  }
  const std::size_t samples = static_cast<std::size_t>(track_.frame_count()) * joints;
  if (angular) rotations_ = gather_unit_rotations(track_);
  // check_positions above: a track that needs positions has its Motion.
  if (relative) {
    relative_.resize(samples);
    compute_root_relative_positions(*track_.motion(), track_.root(), track_.motion_joints(),
                                    relative_);
  }
  if (global) {
    global_.resize(samples);
    compute_global_joint_positions(*track_.motion(), track_.motion_joints(), global_);
  }
}

bool ScoringClip::describes(const Motion& motion, std::span<const int> joints, int root) const {
  const std::span<const int> own = track_.motion_joints();
  return &motion == track_.motion() && root == track_.root() &&
         std::equal(joints.begin(), joints.end(), own.begin(), own.end());
}

const Eigen::MatrixXd* ScoringClip::series(Parameterisation p) const {
  return has_series_[index(p)] ? &series_[index(p)] : nullptr;
}

const std::vector<RankedSeries>* ScoringClip::ranked(Parameterisation p) const {
  return has_series_[index(p)] ? &ranked_[index(p)] : nullptr;
}

}  // namespace motionsim
