#include "rotation/quaternion_mean.h"

#include <Eigen/Eigenvalues>

namespace motionsim::detail {

Eigen::Vector4d mean_rotation_axis(const Eigen::Matrix4d& scatter) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(scatter);
  Eigen::Vector4d axis = solver.eigenvectors().col(3);  // eigenvalues ascend
  for (int k : {3, 0, 1, 2}) {
    if (axis[k] != 0.0) {
      if (axis[k] < 0.0) axis = -axis;
      break;
    }
  }
  return axis;
}

}  // namespace motionsim::detail
