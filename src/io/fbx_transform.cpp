#include "io/fbx_transform.h"

namespace motionsim::detail {

Eigen::Quaterniond fbx_pre_rotation(const FbxModel& model) {
  return euler_to_quaternion(EulerAngles{model.pre_rotation_deg}, EulerOrder::kZYX);
}

Eigen::Quaterniond fbx_post_rotation(const FbxModel& model) {
  return euler_to_quaternion(EulerAngles{model.post_rotation_deg}, EulerOrder::kZYX);
}

FbxLocalTransform fbx_local_transform(const FbxModel& model, EulerOrder order,
                                      const Eigen::Quaterniond& pre, const Eigen::Quaterniond& post,
                                      const Eigen::Vector3d& translation,
                                      const Eigen::Vector3d& rotation_deg,
                                      const Eigen::Vector3d& scaling) {
  FbxLocalTransform out;
  // Same factors, same order as Skeleton::local_rotation.
  out.rotation = pre * euler_to_quaternion(EulerAngles{rotation_deg}, order) * post.conjugate();
  out.scaling = scaling;
  out.translation = translation + model.rotation_offset + model.rotation_pivot;
  const Eigen::Vector3d inner = model.scaling_offset + model.scaling_pivot - model.rotation_pivot -
                                scaling.cwiseProduct(model.scaling_pivot);
  if (!inner.isZero(0.0)) out.translation += out.rotation * inner;
  return out;
}

FbxGlobalTransform fbx_compose(const FbxGlobalTransform& parent, const FbxLocalTransform& local,
                               int inherit_type) {
  FbxGlobalTransform out;
  const Eigen::Matrix3d rotation = local.rotation.toRotationMatrix();
  out.rotation = parent.rotation * local.rotation;
  out.origin = parent.origin + parent.linear * local.translation;
  switch (inherit_type) {
    case 1:  // RSrs
      out.scale = parent.scale.cwiseProduct(local.scaling);
      out.linear = parent.rotation.toRotationMatrix() * rotation * out.scale.asDiagonal();
      break;
    case 2:  // Rrs
      out.scale = local.scaling;
      out.linear = parent.rotation.toRotationMatrix() * rotation * out.scale.asDiagonal();
      break;
    default:  // RrSs
      out.scale = parent.scale.cwiseProduct(local.scaling);
      out.linear = parent.linear * rotation * local.scaling.asDiagonal();
      break;
  }
  return out;
}

}  // namespace motionsim::detail
