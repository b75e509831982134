#include "motionsim/search/clip_features.h"

#include <Eigen/Core>
#include <filesystem>

#include "motionsim/skeleton/forward_kinematics.h"
#include "rotation/quaternion_mean.h"

namespace motionsim {
namespace {

// Each joint's mean rotation over the clip, in Eigen's (x, y, z, w) order.
std::vector<Eigen::Vector4d> mean_axes(const Motion& motion, std::span<const int> joints) {
  std::vector<Eigen::Vector4d> axes;
  axes.reserve(joints.size());
  for (int joint : joints) {
    Eigen::Matrix4d scatter = Eigen::Matrix4d::Zero();
    for (int f = 0; f < motion.frame_count(); ++f) {
      const Eigen::Vector4d q = motion.rotation(f, joint).coeffs();
      scatter.noalias() += q * q.transpose();
    }
    axes.push_back(detail::mean_rotation_axis(scatter));
  }
  return axes;
}

std::string absolute_normal(const std::string& path) {
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::absolute(path, error);
  if (error) absolute = path;
  return absolute.lexically_normal().string();
}

}  // namespace

ClipView ClipFeatures::view() const {
  ClipView out;
  out.name = name;
  out.source_path = source_path;
  out.fps = fps;
  out.frame_count = frame_count;
  out.joint_count = joint_count();
  out.joint_labels = joint_labels;
  out.rig_joint_names = rig_joint_names;
  out.euler_orders = euler_orders;
  out.rotations = rotations;
  out.euler_deg = euler_deg;
  out.positions = positions;
  return out;
}

ClipFeatures extract_clip_features(const Motion& motion, const std::string& source_path,
                                   const JointSelection& selection,
                                   const JointMapOverrides& overrides) {
  const JointSubset subset = select_joints(motion.skeleton(), selection, overrides, source_path);
  const Skeleton& skeleton = motion.skeleton();
  const int frames = motion.frame_count();
  const int joints = static_cast<int>(subset.index.size());
  const auto samples = static_cast<std::size_t>(frames) * static_cast<std::size_t>(joints);

  ClipFeatures out;
  out.source_path = source_path.empty() ? std::string() : absolute_normal(source_path);
  out.name = std::filesystem::path(source_path).stem().string();
  out.fps = motion.fps();
  out.frame_count = frames;
  out.joint_labels = subset.names;
  for (int joint : subset.index) {
    out.rig_joint_names.push_back(skeleton.name(joint));
    out.euler_orders.push_back(skeleton.euler_orders()[joint]);
  }

  const std::vector<Eigen::Vector4d> axes = mean_axes(motion, subset.index);
  out.rotations.resize(samples * 4);
  if (motion.has_euler()) out.euler_deg.resize(samples * 3);
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < joints; ++j) {
      const std::size_t sample = static_cast<std::size_t>(f) * joints + j;
      const Eigen::Quaterniond& q = motion.rotation(f, subset.index[j]);
      // Negation is exact, so every sign-invariant cost is unchanged bit for bit.
      const double sign = q.coeffs().dot(axes[j]) < 0.0 ? -1.0 : 1.0;
      double* r = &out.rotations[sample * 4];
      r[0] = sign * q.w();
      r[1] = sign * q.x();
      r[2] = sign * q.y();
      r[3] = sign * q.z();
      if (motion.has_euler()) {
        const Eigen::Vector3d& e = motion.euler(f, subset.index[j]).xyz_deg;
        for (int k = 0; k < 3; ++k) out.euler_deg[sample * 3 + k] = e[k];
      }
    }
  }

  std::vector<Eigen::Vector3d> positions(samples);
  compute_root_relative_positions(motion, subset.root, subset.index, positions);
  out.positions.resize(samples * 3);
  for (std::size_t s = 0; s < samples; ++s) {
    for (int k = 0; k < 3; ++k) out.positions[s * 3 + k] = positions[s][k];
  }
  return out;
}

}  // namespace motionsim
