#include "motionsim/core/skeleton.h"

#include <unordered_set>

#include "motionsim/core/error.h"

namespace motionsim {

Skeleton::Skeleton(std::vector<JointDesc> joints, const std::string& source) {
  if (joints.empty()) throw_corrupt_input(source, 0, "skeleton has no joints");
  std::unordered_set<std::string> seen;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const JointDesc& joint = joints[i];
    if (joint.name.empty())
      throw_corrupt_input(source, 0, "joint " + std::to_string(i) + " has no name");
    if (!seen.insert(joint.name).second) {
      throw_corrupt_input(source, 0, "joint name '" + joint.name + "' is used twice");
    }
    if (i == 0 && joint.parent != -1)
      throw_corrupt_input(source, 0, "first joint must be the root");
    if (i > 0 && (joint.parent < 0 || joint.parent >= static_cast<int>(i))) {
      throw_corrupt_input(source, 0,
                          "joint '" + joint.name + "' has no valid parent (one root only)");
    }
    if (!joint.rest_offset.allFinite() || !joint.pre_rotation.coeffs().allFinite() ||
        !joint.post_rotation.coeffs().allFinite() || !(joint.pre_rotation.norm() > 0.0) ||
        !(joint.post_rotation.norm() > 0.0) || (joint.end_site && !joint.end_site->allFinite())) {
      throw_corrupt_input(source, 0,
                          "joint '" + joint.name + "' has a non-finite offset or rotation");
    }
  }
  const std::size_t n = joints.size();
  names_.reserve(n);
  parents_.reserve(n);
  rest_offsets_.reserve(n);
  euler_orders_.reserve(n);
  pre_rotations_.reserve(n);
  post_rotations_.reserve(n);
  end_sites_.reserve(n);
  channels_.reserve(n);
  for (JointDesc& joint : joints) {
    names_.push_back(std::move(joint.name));
    parents_.push_back(joint.parent);
    rest_offsets_.push_back(joint.rest_offset);
    euler_orders_.push_back(joint.euler_order);
    pre_rotations_.push_back(joint.pre_rotation.normalized());
    post_rotations_.push_back(joint.post_rotation.normalized());
    end_sites_.push_back(joint.end_site);
    channels_.push_back(std::move(joint.channels));
  }
}

Skeleton Skeleton::with_posed_positions(std::vector<Eigen::Vector3d> positions,
                                        std::optional<TopologyJoints> topology) const {
  if (positions.size() % names_.size() != 0)
    throw_corrupt_input({}, 0, "posed positions are not a whole number of frames");
  for (const Eigen::Vector3d& p : positions) {
    if (!p.allFinite()) throw_corrupt_input({}, 0, "posed positions are not finite");
  }
  if (topology) {
    for (int j : topology->index) {
      if (j < -1 || j >= joint_count()) throw_corrupt_input({}, 0, "topology joint out of range");
    }
  }
  Skeleton out = *this;
  out.posed_positions_ = std::move(positions);
  out.topology_ = std::move(topology);
  return out;
}

std::optional<int> Skeleton::find(std::string_view name) const {
  for (int i = 0; i < joint_count(); ++i) {
    if (names_[i] == name) return i;
  }
  return std::nullopt;
}

Eigen::Quaterniond Skeleton::local_rotation(int joint, const EulerAngles& angles) const {
  return pre_rotations_[joint] * euler_to_quaternion(angles, euler_orders_[joint]) *
         post_rotations_[joint].conjugate();
}

EulerAngles Skeleton::animated_euler(int joint, const Eigen::Quaterniond& full,
                                     const EulerAngles* previous) const {
  return quaternion_to_euler(pre_rotations_[joint].conjugate() * full * post_rotations_[joint],
                             euler_orders_[joint], previous);
}

std::vector<JointDesc> Skeleton::descs() const {
  std::vector<JointDesc> out(names_.size());
  for (std::size_t i = 0; i < names_.size(); ++i) {
    out[i].name = names_[i];
    out[i].parent = parents_[i];
    out[i].rest_offset = rest_offsets_[i];
    out[i].euler_order = euler_orders_[i];
    out[i].pre_rotation = pre_rotations_[i];
    out[i].post_rotation = post_rotations_[i];
    out[i].end_site = end_sites_[i];
    out[i].channels = channels_[i];
  }
  return out;
}

}  // namespace motionsim
