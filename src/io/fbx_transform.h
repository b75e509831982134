#pragma once
// The FBX node transform (as the FBX SDK documents it).
//
// Local transform of a node, applied to a point x of the node's space:
//   L = T * Roff * Rp * Rpre * R * Rpost^-1 * Rp^-1 * Soff * Sp * S * Sp^-1
// with T = Lcl Translation, R = Lcl Rotation in the node's RotationOrder,
// S = Lcl Scaling, Roff/Rp = RotationOffset/RotationPivot, Soff/Sp =
// ScalingOffset/ScalingPivot (translations), Rpre/Rpost = PreRotation/
// PostRotation (Euler XYZ, i.e. R = Rz Ry Rx). Multiplied out:
//   L(x) = Rl S x + T + Roff + Rp + Rl (Soff + Sp - Rp - S Sp),
//   Rl   = Rpre R Rpost^-1.
// Global transforms by InheritType (the parent's global linear part Mp,
// its rotation Qp and its accumulated scale Sgp):
//   RrSs (0): M = Mp Rl S;          RSrs (1): M = Qp Rl (Sgp S);
//   Rrs  (2): M = Qp Rl S;
// and in every case the origin is Mp (local translation part) + parent
// origin, so a parent's scale moves its children. The rigid rotation of a
// node is Qp Rl (exact for uniform scales; with a non-uniform scale under
// RrSs, which shears, it is the rotation the curves author).

#include <Eigen/Geometry>

#include "io/fbx_scene.h"
#include "motionsim/rotation/euler.h"

namespace motionsim::detail {

struct FbxLocalTransform {
  Eigen::Quaterniond rotation;  // Rl = Rpre R Rpost^-1
  Eigen::Vector3d scaling;      // S
  Eigen::Vector3d translation;  // of the affine map, pivots included
};

struct FbxGlobalTransform {
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

// Rpre and Rpost of a model (FBX XYZ Euler).
Eigen::Quaterniond fbx_pre_rotation(const FbxModel& model);
Eigen::Quaterniond fbx_post_rotation(const FbxModel& model);

// `order` is the model's rotation order converted (euler_order_from_fbx),
// `pre` / `post` its fbx_pre_rotation / fbx_post_rotation.
FbxLocalTransform fbx_local_transform(const FbxModel& model, EulerOrder order,
                                      const Eigen::Quaterniond& pre, const Eigen::Quaterniond& post,
                                      const Eigen::Vector3d& translation,
                                      const Eigen::Vector3d& rotation_deg,
                                      const Eigen::Vector3d& scaling);

FbxGlobalTransform fbx_compose(const FbxGlobalTransform& parent, const FbxLocalTransform& local,
                               int inherit_type);

}  // namespace motionsim::detail
