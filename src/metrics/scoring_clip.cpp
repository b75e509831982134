#include "motionsim/metrics/scoring_clip.h"

#include <algorithm>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim {

std::vector<Eigen::Quaterniond> gather_unit_rotations(const Motion& motion,
                                                      std::span<const int> joints) {
  std::vector<Eigen::Quaterniond> out;
  out.reserve(static_cast<std::size_t>(motion.frame_count()) * joints.size());
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j : joints) out.push_back(motion.rotation(f, j).normalized());
  }
  return out;
}

ScoringClip::ScoringClip(const Motion& motion, std::vector<int> joints, int root,
                         std::span<const Metric> metrics)
    : motion_(&motion), joints_(std::move(joints)), root_(root) {
  const auto in_range = [&](int j) { return j >= 0 && j < motion.joint_count(); };
  if (!in_range(root_)) throw_incompatible("root joint index out of range");
  for (int j : joints_) {
    if (!in_range(j)) {
      throw_incompatible("joint index " + std::to_string(j) + " out of range (" +
                         std::to_string(motion.joint_count()) + " joints)");
    }
  }
  std::array<bool, 5> wants_orders{};
  bool angular = false, relative = false, global = false;
  for (const Metric& metric : metrics) {
    if (metric.is_correlation()) {
      has_series_[index(metric.parameterisation())] = true;
      if (metric.method() != CorrelationMethod::kPearson)
        wants_orders[index(metric.parameterisation())] = true;
      continue;
    }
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
    own_axes_ = hemisphere_axes(motion, joints_);
  }
  for (Parameterisation p : kAllParameterisations) {
    const std::size_t k = index(p);
    if (!has_series_[k]) continue;
    // extract_series, with the axes found once for both hemisphere parameterisations.
    const int dims = parameterisation_dims(p);
    series_[k].resize(motion.frame_count(), static_cast<Eigen::Index>(joints_.size()) * dims);
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      const Eigen::Vector4d axis = own_axes_.empty() ? Eigen::Vector4d::Zero() : own_axes_[i];
      write_joint_series(motion, joints_[i], p, axis, series_[k],
                         static_cast<Eigen::Index>(i) * dims);
    }
    const auto rows = static_cast<std::size_t>(series_[k].rows());
    ranked_[k].reserve(static_cast<std::size_t>(series_[k].cols()));
    for (Eigen::Index c = 0; c < series_[k].cols(); ++c) {
      ranked_[k].push_back(rank_series({series_[k].col(c).data(), rows}, wants_orders[k]));
    }
    has_orders_[k] = wants_orders[k];
  }
  const std::size_t samples = static_cast<std::size_t>(motion.frame_count()) * joints_.size();
  if (angular) rotations_ = gather_unit_rotations(motion, joints_);
  if (relative) {
    relative_.resize(samples);
    compute_root_relative_positions(motion, root_, joints_, relative_);
  }
  if (global) {
    global_.resize(samples);
    compute_global_joint_positions(motion, joints_, global_);
  }
}

bool ScoringClip::describes(const Motion& motion, std::span<const int> joints, int root) const {
  return &motion == motion_ && root == root_ &&
         std::equal(joints.begin(), joints.end(), joints_.begin(), joints_.end());
}

const Eigen::MatrixXd* ScoringClip::series(Parameterisation p) const {
  return has_series_[index(p)] ? &series_[index(p)] : nullptr;
}

const std::vector<RankedSeries>* ScoringClip::ranked(Parameterisation p) const {
  return has_series_[index(p)] ? &ranked_[index(p)] : nullptr;
}

}  // namespace motionsim
