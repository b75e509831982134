#pragma once
// An immutable joint hierarchy stored as parallel arrays, parents first.
//
// Built once by a loader (or the synthetic generator) from JointDesc values
// and validated then; every Motion shares its Skeleton through a
// shared_ptr<const Skeleton>.

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/rotation/euler.h"

namespace motionsim {

// The animated channels a source file gives a joint, in the file's order.
// Kept so that a BVH writer can reproduce the layout it read.
enum class Channel : unsigned char {
  kXposition,
  kYposition,
  kZposition,
  kXrotation,
  kYrotation,
  kZrotation
};

struct JointDesc {
  std::string name;
  int parent = -1;  // index into the joint list, -1 for the root; must be < own index
  // Translation from the parent in the parent's frame (BVH OFFSET, FBX default
  // local translation), in the file's length unit.
  Eigen::Vector3d rest_offset = Eigen::Vector3d::Zero();
  EulerOrder euler_order = EulerOrder::kZXY;
  // Fixed rotation applied before the animated one (FBX PreRotation);
  // identity for BVH.
  Eigen::Quaterniond pre_rotation = Eigen::Quaterniond::Identity();
  // Fixed rotation whose inverse is applied after the animated one (FBX
  // PostRotation): the full local rotation is
  //   pre_rotation * animated * post_rotation^-1.
  // Identity for BVH. (FBX rotation and scaling pivots and offsets have no
  // field: a loader folds them into the per-frame translation.)
  Eigen::Quaterniond post_rotation = Eigen::Quaterniond::Identity();
  // BVH "End Site" offset below this joint, if the file has one.
  std::optional<Eigen::Vector3d> end_site;
  std::vector<Channel> channels;
};

// The paper joints (root, lshoulder, lelbow, lhip, lknee, rshoulder, relbow,
// rhip, rknee) as the joint resolver's topology rule found them on a posed
// clip (see skeleton/joint_map.h), kept with the skeleton so that a
// skeleton cut down to some joints (keep_joint_chains) still knows them.
struct TopologyJoints {
  std::vector<int> index;  // one per paper joint, -1 where not found
  std::string problem;     // why not all were found; empty when all were
  std::string found;       // what was found, for messages
  bool complete() const { return problem.empty(); }
};

class Skeleton {
 public:
  // Validates (non-empty, exactly one root at index 0, parents before
  // children, unique non-empty names, finite offsets) and throws
  // Error(kCorruptInput) naming `source` otherwise.
  explicit Skeleton(std::vector<JointDesc> joints, const std::string& source = {});

  int joint_count() const { return static_cast<int>(names_.size()); }
  std::span<const std::string> names() const { return names_; }
  std::span<const int> parents() const { return parents_; }
  std::span<const Eigen::Vector3d> rest_offsets() const { return rest_offsets_; }
  std::span<const EulerOrder> euler_orders() const { return euler_orders_; }
  std::span<const Eigen::Quaterniond> pre_rotations() const { return pre_rotations_; }
  std::span<const Eigen::Quaterniond> post_rotations() const { return post_rotations_; }
  // pre_rotation * euler_to_quaternion(angles, order) * post_rotation^-1 of
  // `joint`: the full local rotation for authored Euler angles.
  Eigen::Quaterniond local_rotation(int joint, const EulerAngles& angles) const;
  // The Euler angles of the joint's animated rotation within a full local
  // rotation (the inverse of local_rotation, branch nearest `previous`).
  EulerAngles animated_euler(int joint, const Eigen::Quaterniond& full,
                             const EulerAngles* previous = nullptr) const;
  std::span<const std::optional<Eigen::Vector3d>> end_sites() const { return end_sites_; }
  std::span<const Channel> channels(int joint) const { return channels_[joint]; }

  const std::string& name(int joint) const { return names_[joint]; }
  int parent(int joint) const { return parents_[joint]; }

  // Exact name match; std::nullopt when absent.
  std::optional<int> find(std::string_view name) const;

  // The description this skeleton was built from (for builders that derive
  // a new skeleton from an old one).
  std::vector<JointDesc> descs() const;

  // Global joint positions of a few frames of the clip this skeleton was
  // loaded with, frame-major (frame k, joint j at k * joint_count() + j):
  // what the joint resolver's topology rule reads (rest offsets alone do not
  // say which way is up or left on every rig). Empty for a skeleton built
  // without a clip. Loaders attach them (skeleton/posed_frames.h).
  std::span<const Eigen::Vector3d> posed_positions() const { return posed_positions_; }
  int posed_frame_count() const {
    return names_.empty() ? 0 : static_cast<int>(posed_positions_.size() / names_.size());
  }
  // What the topology rule found on those frames, computed once by the
  // loader (skeleton/joint_map.h reads it); nullptr when not computed.
  const TopologyJoints* topology_joints() const { return topology_ ? &*topology_ : nullptr; }
  // A copy carrying `positions` (a whole number of frames, finite; throws
  // Error(kCorruptInput) otherwise) and, optionally, the topology rule's
  // result on them (joint indices in range or -1).
  Skeleton with_posed_positions(std::vector<Eigen::Vector3d> positions,
                                std::optional<TopologyJoints> topology = std::nullopt) const;

 private:
  std::vector<std::string> names_;
  std::vector<int> parents_;
  std::vector<Eigen::Vector3d> rest_offsets_;
  std::vector<EulerOrder> euler_orders_;
  std::vector<Eigen::Quaterniond> pre_rotations_;
  std::vector<Eigen::Quaterniond> post_rotations_;
  std::vector<std::optional<Eigen::Vector3d>> end_sites_;
  std::vector<std::vector<Channel>> channels_;
  std::vector<Eigen::Vector3d> posed_positions_;
  std::optional<TopologyJoints> topology_;
};

}  // namespace motionsim
