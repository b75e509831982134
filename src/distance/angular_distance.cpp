#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "distance/check_sizes.h"
#include "motionsim/distance/distance.h"

namespace motionsim {

double angular_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // |a . b| = cos(half the angle between the rotations); rounding can push it
  // just above 1. std::min(x, 1) keeps a NaN (it returns x unless 1 < x).
  const double cos_half_angle = std::min(std::abs(a.dot(b)), 1.0);
  return std::numbers::inv_pi * 2.0 * std::acos(cos_half_angle);
}

double angular_frame_distance(std::span<const Eigen::Quaterniond> a, std::span<const Eigen::Quaterniond> b) {
  assert(a.size() == b.size());
  double total = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) total += angular_distance(a[j], b[j]);
  return total;
}

double angular_distance_total(std::span<const Eigen::Quaterniond> a, std::span<const Eigen::Quaterniond> b,
                              int joint_count, std::span<double> out_joint_totals) {
  const int frames = detail::checked_frame_count(a.size(), b.size(), joint_count, out_joint_totals,
                                                 "angular distance");
  const auto joints = static_cast<std::size_t>(joint_count);
  double total = 0.0;
  for (std::size_t f = 0; f < static_cast<std::size_t>(frames); ++f) {
    for (std::size_t j = 0; j < joints; ++j) {
      const double d = angular_distance(a[f * joints + j], b[f * joints + j]);
      total += d;
      if (!out_joint_totals.empty()) out_joint_totals[j] += d;
    }
  }
  return total;
}

}  // namespace motionsim
