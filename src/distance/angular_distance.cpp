#include <cassert>
#include <cmath>
#include <numbers>

#include "distance/check_sizes.h"
#include "motionsim/distance/distance.h"

namespace motionsim {

double angular_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // For unit quaternions |a . b| is the w of the relative rotation
  // r = conj(a) * b, i.e. cos(half the angle), so eq. 1 is
  // (2/pi) * atan2(|r.vec|, |r.w|). That form is used because acos is
  // ill-conditioned near 1: rounding |q|^2 to 1 - 1e-16 would give a
  // "self-distance" of 1e-8, where atan2 gives exactly 0 (r.vec of q vs q
  // cancels exactly). It also tolerates quaternions that are not exactly unit.
  const Eigen::Quaterniond relative = a.conjugate() * b;
  return std::numbers::inv_pi * 2.0 * std::atan2(relative.vec().norm(), std::abs(relative.w()));
}

double angular_frame_distance(std::span<const Eigen::Quaterniond> a,
                              std::span<const Eigen::Quaterniond> b) {
  assert(a.size() == b.size());
  double total = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) total += angular_distance(a[j], b[j]);
  return total;
}

double angular_distance_total(std::span<const Eigen::Quaterniond> a,
                              std::span<const Eigen::Quaterniond> b, int joint_count,
                              std::span<double> out_joint_totals) {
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
