#include "distance/check_sizes.h"
#include "motionsim/distance/distance.h"

namespace motionsim {

double velocity_distance_total(std::span<const Eigen::Vector3d> a,
                               std::span<const Eigen::Vector3d> b, int joint_count,
                               std::span<double> out_joint_totals) {
  const int frames = detail::checked_frame_count(a.size(), b.size(), joint_count, out_joint_totals,
                                                 "velocity distance");
  const auto joints = static_cast<std::size_t>(joint_count);
  double total = 0.0;
  // Frame f's velocity is p(f) - p(f - 1), so the first frame has none.
  for (std::size_t f = 1; f < static_cast<std::size_t>(frames); ++f) {
    for (std::size_t j = 0; j < joints; ++j) {
      const std::size_t now = f * joints + j;
      const std::size_t before = now - joints;
      const double d = ((a[now] - a[before]) - (b[now] - b[before])).norm();
      total += d;
      if (!out_joint_totals.empty()) out_joint_totals[j] += d;
    }
  }
  return total;
}

}  // namespace motionsim
