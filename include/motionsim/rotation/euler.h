#pragma once
// Euler angle conventions and conversions.
//
// Convention used everywhere in motionsim: an EulerOrder names the axes in
// the order their rotations are multiplied, left to right, which is also the
// order BVH writes its rotation channels. kZXY means R = Rz(z) * Rx(x) * Ry(y):
// applied to a vector, Y acts first. Angles are always passed as one
// EulerAngles value (x, y, z in degrees) whatever the order, never as a bare
// triple in channel order.
//
// FBX names orders the other way round (by the order the rotations act):
// FBX eEulerXYZ is R = Rz * Ry * Rx, i.e. EulerOrder::kZYX here.

#include <Eigen/Geometry>
#include <optional>
#include <string_view>

namespace motionsim {

enum class EulerOrder : unsigned char { kXYZ, kXZY, kYXZ, kYZX, kZXY, kZYX };

// Rotation angles in degrees about the X, Y and Z axes.
struct EulerAngles {
  Eigen::Vector3d xyz_deg = Eigen::Vector3d::Zero();
};

// "ZXY" <-> EulerOrder::kZXY (case-insensitive parse).
std::string_view euler_order_name(EulerOrder order);
std::optional<EulerOrder> parse_euler_order(std::string_view name);

// Axis index (0 = X, 1 = Y, 2 = Z) of the rotation at position `position`
// (0 = leftmost factor) of the product.
int euler_axis(EulerOrder order, int position);

// The FBX enum value (eEulerXYZ = 0 ... eEulerZYX = 5, eSphericXYZ unsupported)
// converted to the product order used here.
std::optional<EulerOrder> euler_order_from_fbx(int fbx_rotation_order);

Eigen::Quaterniond euler_to_quaternion(const EulerAngles& angles, EulerOrder order);

// Decomposes `q` into angles of `order`. Of all equivalent angle triples
// (the two branches of the decomposition, each angle shifted by multiples of
// 360 degrees), returns the one nearest `previous` when given, so that
// decomposing a sampled curve frame by frame yields a continuous curve.
EulerAngles quaternion_to_euler(const Eigen::Quaterniond& q, EulerOrder order,
                                const EulerAngles* previous = nullptr);

// Shifts each angle of `angles` by a multiple of 360 degrees to lie within
// 180 degrees of the matching angle of `previous` (curve unwrapping).
EulerAngles unwrap_euler(const EulerAngles& angles, const EulerAngles& previous);

}  // namespace motionsim
