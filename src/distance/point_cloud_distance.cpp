#include <algorithm>
#include <cmath>

#include "distance/check_sizes.h"
#include "motionsim/core/error.h"
#include "motionsim/distance/distance.h"

namespace motionsim {
namespace {

// Running sums of Kovar and Gleicher's closed form over point pairs (a_i, b_i),
// projected on the ground plane (x, z); Y is vertical.
struct FitSums {
  double count = 0.0;
  double ax = 0.0, az = 0.0, bx = 0.0, bz = 0.0;
  double cross = 0.0;  // sum of x z' - x' z
  double dot = 0.0;    // sum of x x' + z z'

  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    count += 1.0;
    ax += a.x();
    az += a.z();
    bx += b.x();
    bz += b.z();
    cross += a.x() * b.z() - b.x() * a.z();
    dot += a.x() * b.x() + a.z() * b.z();
  }

  // Equal weights 1 / count, so the weighted sums are means.
  GroundPlaneTransform solve() const {
    const double inv = 1.0 / count;
    const double xbar = ax * inv, zbar = az * inv, xbar_b = bx * inv, zbar_b = bz * inv;
    GroundPlaneTransform out;
    out.theta_rad = std::atan2(cross * inv - (xbar * zbar_b - xbar_b * zbar),
                               dot * inv - (xbar * xbar_b + zbar * zbar_b));
    const double c = std::cos(out.theta_rad), s = std::sin(out.theta_rad);
    out.x0 = xbar - xbar_b * c - zbar_b * s;
    out.z0 = zbar + xbar_b * s - zbar_b * c;
    return out;
  }
};

}  // namespace

Eigen::Isometry3d GroundPlaneTransform::isometry() const {
  // Rotation about +Y by theta maps (x, z) to (x cos + z sin, -x sin + z cos),
  // the rotation the closed form above is derived for.
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translate(Eigen::Vector3d(x0, 0.0, z0));
  out.rotate(Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitY()));
  return out;
}

GroundPlaneTransform fit_ground_plane(std::span<const Eigen::Vector3d> a,
                                      std::span<const Eigen::Vector3d> b) {
  if (a.empty() || a.size() != b.size()) {
    throw_incompatible("ground-plane fit: point clouds of " + std::to_string(a.size()) + " and " +
                       std::to_string(b.size()) + " points");
  }
  FitSums sums;
  for (std::size_t i = 0; i < a.size(); ++i) sums.add(a[i], b[i]);
  return sums.solve();
}

double point_cloud_distance_total(std::span<const Eigen::Vector3d> a,
                                  std::span<const Eigen::Vector3d> b, int joint_count,
                                  std::span<double> out_joint_totals, int half_window) {
  const int frames = detail::checked_frame_count(a.size(), b.size(), joint_count, out_joint_totals,
                                                 "point cloud distance");
  // The bound keeps f + half_window far from int overflow.
  if (!(half_window >= 0 && half_window <= (1 << 20))) {
    throw_invalid_argument("point cloud distance: window half-width " +
                           std::to_string(half_window) + " outside [0, 2^20]");
  }
  const auto joints = static_cast<std::size_t>(joint_count);
  double total = 0.0;
  for (int f = 0; f < frames; ++f) {
    // The window's frames are visited twice (fit, then distances) instead of
    // being gathered: no allocation, and clamping is just an index clamp.
    FitSums sums;
    for (int k = f - half_window; k <= f + half_window; ++k) {
      const auto base = static_cast<std::size_t>(std::clamp(k, 0, frames - 1)) * joints;
      for (std::size_t j = 0; j < joints; ++j) sums.add(a[base + j], b[base + j]);
    }
    const Eigen::Isometry3d fit = sums.solve().isometry();
    for (int k = f - half_window; k <= f + half_window; ++k) {
      const auto base = static_cast<std::size_t>(std::clamp(k, 0, frames - 1)) * joints;
      for (std::size_t j = 0; j < joints; ++j) {
        const double d = (a[base + j] - fit * b[base + j]).norm();
        total += d;
        if (!out_joint_totals.empty()) out_joint_totals[j] += d;
      }
    }
  }
  return total;
}

}  // namespace motionsim
