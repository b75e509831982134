#pragma once
// The mean rotation of a set of quaternions, shared by the parameterisations
// (hemispherization) and library search (consistent hemispheres).

#include <Eigen/Core>

namespace motionsim::detail {

// Markley et al. (2007, "Averaging quaternions"): the principal eigenvector
// of the scatter matrix sum_f q_f q_f^T, in Eigen's (x, y, z, w) coefficient
// order. The scatter does not change when any q_f is replaced by -q_f, so the
// mean is independent of the signs a clip happens to store. Its own sign is
// arbitrary, so it is fixed to w >= 0 (first non-zero of w, x, y, z
// positive): the representative whose angle is at most 180 degrees, which
// keeps results independent of the solver.
Eigen::Vector4d mean_rotation_axis(const Eigen::Matrix4d& scatter);

}  // namespace motionsim::detail
