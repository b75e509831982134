#include <cassert>

#include "distance/check_sizes.h"
#include "motionsim/distance/distance.h"

namespace motionsim {

double position_frame_distance(std::span<const Eigen::Vector3d> a,
                               std::span<const Eigen::Vector3d> b) {
  assert(a.size() == b.size());
  double total = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) total += (a[j] - b[j]).norm();
  return total;
}

double position_distance_total(std::span<const Eigen::Vector3d> a,
                               std::span<const Eigen::Vector3d> b, int joint_count,
                               std::span<double> out_joint_totals) {
  const int frames = detail::checked_frame_count(a.size(), b.size(), joint_count, out_joint_totals,
                                                 "position distance");
  const auto joints = static_cast<std::size_t>(joint_count);
  double total = 0.0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(frames); ++f) {
    for (std::size_t j = 0; j < joints; ++j) {
      const double d = (a[f * joints + j] - b[f * joints + j]).norm();
      total += d;
      if (!out_joint_totals.empty()) out_joint_totals[j] += d;
    }
  }
  return total;
}

}  // namespace motionsim
