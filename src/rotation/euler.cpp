#include "motionsim/rotation/euler.h"

#include <array>
#include <cctype>
#include <cmath>
#include <numbers>

namespace motionsim {
namespace {

constexpr std::array<std::array<int, 3>, 6> kAxes = {{
    {0, 1, 2},  // XYZ
    {0, 2, 1},  // XZY
    {1, 0, 2},  // YXZ
    {1, 2, 0},  // YZX
    {2, 0, 1},  // ZXY
    {2, 1, 0},  // ZYX
}};
constexpr std::array<std::string_view, 6> kNames = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double wrap_near(double angle_deg, double reference_deg) {
  return angle_deg - 360.0 * std::round((angle_deg - reference_deg) / 360.0);
}

double squared_gap(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).squaredNorm();
}

}  // namespace

std::string_view euler_order_name(EulerOrder order) { return kNames[static_cast<int>(order)]; }

std::optional<EulerOrder> parse_euler_order(std::string_view name) {
  if (name.size() != 3) return std::nullopt;
  for (int i = 0; i < 6; ++i) {
    bool same = true;
    for (int c = 0; c < 3; ++c) {
      same = same && std::toupper(static_cast<unsigned char>(name[c])) == kNames[i][c];
    }
    if (same) return static_cast<EulerOrder>(i);
  }
  return std::nullopt;
}

int euler_axis(EulerOrder order, int position) { return kAxes[static_cast<int>(order)][position]; }

std::optional<EulerOrder> euler_order_from_fbx(int fbx_rotation_order) {
  // FBX lists the axes in the order they act; the product reverses them.
  switch (fbx_rotation_order) {
    case 0:
      return EulerOrder::kZYX;  // eEulerXYZ
    case 1:
      return EulerOrder::kYZX;  // eEulerXZY
    case 2:
      return EulerOrder::kXZY;  // eEulerYZX: Y acts first, then Z, then X
    case 3:
      return EulerOrder::kZXY;  // eEulerYXZ
    case 4:
      return EulerOrder::kYXZ;  // eEulerZXY
    case 5:
      return EulerOrder::kXYZ;  // eEulerZYX
    default:
      return std::nullopt;  // eSphericXYZ and anything else
  }
}

Eigen::Quaterniond euler_to_quaternion(const EulerAngles& angles, EulerOrder order) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int position = 0; position < 3; ++position) {
    const int axis = euler_axis(order, position);
    q = q * Eigen::Quaterniond(
                Eigen::AngleAxisd(angles.xyz_deg[axis] / kDegPerRad, Eigen::Vector3d::Unit(axis)));
  }
  return q;
}

EulerAngles unwrap_euler(const EulerAngles& angles, const EulerAngles& previous) {
  EulerAngles out;
  for (int axis = 0; axis < 3; ++axis) {
    out.xyz_deg[axis] = wrap_near(angles.xyz_deg[axis], previous.xyz_deg[axis]);
  }
  return out;
}

EulerAngles quaternion_to_euler(const Eigen::Quaterniond& q, EulerOrder order,
                                const EulerAngles* previous) {
  const int a0 = euler_axis(order, 0);
  const int a1 = euler_axis(order, 1);
  const int a2 = euler_axis(order, 2);
  // Eigen's eulerAngles(a0, a1, a2) returns (u, v, w) with R = R_a0(u) R_a1(v) R_a2(w).
  const Eigen::Vector3d uvw =
      q.normalized().toRotationMatrix().eulerAngles(a0, a1, a2) * kDegPerRad;

  // The other branch of a Tait-Bryan decomposition: (u + 180, 180 - v, w + 180).
  const Eigen::Vector3d branch[2] = {
      uvw, Eigen::Vector3d(uvw[0] + 180.0, 180.0 - uvw[1], uvw[2] + 180.0)};
  EulerAngles best;
  double best_gap = INFINITY;
  for (const Eigen::Vector3d& candidate : branch) {
    EulerAngles angles;
    angles.xyz_deg[a0] = candidate[0];
    angles.xyz_deg[a1] = candidate[1];
    angles.xyz_deg[a2] = candidate[2];
    if (previous == nullptr) {
      // Without a reference, prefer the branch whose middle angle lies in [-90, 90].
      for (int axis = 0; axis < 3; ++axis)
        angles.xyz_deg[axis] = wrap_near(angles.xyz_deg[axis], 0.0);
      if (std::abs(angles.xyz_deg[a1]) <= 90.0 + 1e-9) return angles;
      best = angles;
      continue;
    }
    angles = unwrap_euler(angles, *previous);
    const double gap = squared_gap(angles.xyz_deg, previous->xyz_deg);
    if (gap < best_gap) {
      best_gap = gap;
      best = angles;
    }
  }
  return best;
}

}  // namespace motionsim
