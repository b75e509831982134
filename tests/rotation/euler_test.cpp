#include "motionsim/rotation/euler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace motionsim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr EulerOrder kOrders[] = {EulerOrder::kXYZ, EulerOrder::kXZY, EulerOrder::kYXZ,
                                  EulerOrder::kYZX, EulerOrder::kZXY, EulerOrder::kZYX};

EulerAngles deg(double x, double y, double z) {
  EulerAngles angles;
  angles.xyz_deg = Eigen::Vector3d(x, y, z);
  return angles;
}

// The product named by the order's letters, built from Eigen's AngleAxis
// independently of euler_to_quaternion: "ZXY" -> Rz(z) * Rx(x) * Ry(y).
Eigen::Quaterniond angle_axis_product(const EulerAngles& angles, EulerOrder order) {
  const std::string_view name = euler_order_name(order);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (char letter : name) {
    const int axis = letter - 'X';
    q = q * Eigen::Quaterniond(
                Eigen::AngleAxisd(angles.xyz_deg[axis] * kPi / 180.0, Eigen::Vector3d::Unit(axis)));
  }
  return q;
}

// The two quaternions' rotations differ by this angle (radians); q and -q are 0 apart.
double rotation_gap(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// The round trip of the brief: Euler -> quaternion -> matrix -> quaternion -> Euler.
EulerAngles round_trip(const EulerAngles& angles, EulerOrder order) {
  const Eigen::Matrix3d m = euler_to_quaternion(angles, order).toRotationMatrix();
  return quaternion_to_euler(Eigen::Quaterniond(m), order);
}

TEST(EulerOrderTest, NamesParseBothWays) {
  EXPECT_EQ(euler_order_name(EulerOrder::kZXY), "ZXY");
  EXPECT_EQ(euler_order_name(EulerOrder::kXYZ), "XYZ");
  for (EulerOrder order : kOrders) EXPECT_EQ(parse_euler_order(euler_order_name(order)), order);
  EXPECT_EQ(parse_euler_order("zxy"), EulerOrder::kZXY);  // case-insensitive
  EXPECT_EQ(parse_euler_order("ZZY"), std::nullopt);
  EXPECT_EQ(parse_euler_order("XY"), std::nullopt);
  EXPECT_EQ(parse_euler_order("XYZW"), std::nullopt);
}

TEST(EulerOrderTest, AxisPositionsFollowTheName) {
  // kZXY = Rz * Rx * Ry: Z leftmost, then X, then Y.
  EXPECT_EQ(euler_axis(EulerOrder::kZXY, 0), 2);
  EXPECT_EQ(euler_axis(EulerOrder::kZXY, 1), 0);
  EXPECT_EQ(euler_axis(EulerOrder::kZXY, 2), 1);
  for (EulerOrder order : kOrders) {
    for (int position = 0; position < 3; ++position) {
      EXPECT_EQ(euler_axis(order, position), euler_order_name(order)[position] - 'X');
    }
  }
}

TEST(EulerOrderTest, FbxOrdersAreReversed) {
  // FBX eEulerXYZ (0) applies X first: R = Rz * Ry * Rx, which is kZYX here;
  // the FBX SDK enum runs XYZ, XZY, YZX, YXZ, ZXY, ZYX, SphericXYZ.
  EXPECT_EQ(euler_order_from_fbx(0), EulerOrder::kZYX);
  EXPECT_EQ(euler_order_from_fbx(1), EulerOrder::kYZX);
  // eEulerYZX: Y acts first, then Z, then X: R = Rx Rz Ry (kXZY); eEulerYXZ: R = Rz Rx Ry.
  EXPECT_EQ(euler_order_from_fbx(2), EulerOrder::kXZY);
  EXPECT_EQ(euler_order_from_fbx(3), EulerOrder::kZXY);
  EXPECT_EQ(euler_order_from_fbx(4), EulerOrder::kYXZ);
  EXPECT_EQ(euler_order_from_fbx(5), EulerOrder::kXYZ);
  EXPECT_EQ(euler_order_from_fbx(6), std::nullopt);  // eSphericXYZ
  EXPECT_EQ(euler_order_from_fbx(-1), std::nullopt);
}

TEST(EulerToQuaternionTest, QuarterTurnsAboutEachAxis) {
  // A rotation by t about unit axis u is (cos(t/2), sin(t/2) u); t = 90 gives cos 45 = sin 45 =
  // sqrt(1/2).
  const double h = std::sqrt(0.5);
  for (EulerOrder order : kOrders) {
    const Eigen::Quaterniond qx = euler_to_quaternion(deg(90, 0, 0), order);
    const Eigen::Quaterniond qy = euler_to_quaternion(deg(0, 90, 0), order);
    const Eigen::Quaterniond qz = euler_to_quaternion(deg(0, 0, 90), order);
    EXPECT_TRUE(qx.coeffs().isApprox(Eigen::Vector4d(h, 0, 0, h), 1e-15))
        << euler_order_name(order);  // x,y,z,w
    EXPECT_TRUE(qy.coeffs().isApprox(Eigen::Vector4d(0, h, 0, h), 1e-15))
        << euler_order_name(order);
    EXPECT_TRUE(qz.coeffs().isApprox(Eigen::Vector4d(0, 0, h, h), 1e-15))
        << euler_order_name(order);
  }
  // 180 about Y: (cos 90, 0, sin 90, 0) = (0, 0, 1, 0) in (w, x, y, z).
  const Eigen::Quaterniond half = euler_to_quaternion(deg(0, 180, 0), EulerOrder::kZXY);
  EXPECT_NEAR(half.w(), 0.0, 1e-15);
  EXPECT_NEAR(half.y(), 1.0, 1e-15);
}

TEST(EulerToQuaternionTest, ZxyIsRzRxRy) {
  const EulerAngles angles = deg(30, -50, 70);
  const double r = kPi / 180.0;
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(70 * r, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(30 * r, Eigen::Vector3d::UnitX()) *
                                      Eigen::AngleAxisd(-50 * r, Eigen::Vector3d::UnitY());
  EXPECT_LT(rotation_gap(euler_to_quaternion(angles, EulerOrder::kZXY), expected), 1e-14);

  // By hand, with x = 90 and z = 90 in ZXY, Y (= 0) acts first, then X, then Z:
  // Rx(90) takes (0,0,1) to (0,-1,0); Rz(90) takes (0,-1,0) to (1,0,0).
  const Eigen::Vector3d moved =
      euler_to_quaternion(deg(90, 0, 90), EulerOrder::kZXY) * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(moved.isApprox(Eigen::Vector3d::UnitX(), 1e-15)) << moved.transpose();
}

TEST(EulerToQuaternionTest, EveryOrderMatchesTheAngleAxisProductOfItsName) {
  const EulerAngles angles = deg(-20, 35, 110);
  for (EulerOrder order : kOrders) {
    EXPECT_LT(rotation_gap(euler_to_quaternion(angles, order), angle_axis_product(angles, order)),
              1e-14)
        << euler_order_name(order);
  }
  // The orders really differ: ZXY and XYZ of the same angles are different rotations.
  EXPECT_GT(rotation_gap(euler_to_quaternion(angles, EulerOrder::kZXY),
                         euler_to_quaternion(angles, EulerOrder::kXYZ)),
            0.1);
}

TEST(QuaternionToEulerTest, RandomRoundTripsInEveryOrder) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> outer(-179.0, 179.0);
  std::uniform_real_distribution<double> middle(-89.0, 89.0);
  for (EulerOrder order : kOrders) {
    for (int trial = 0; trial < 200; ++trial) {
      EulerAngles angles;
      angles.xyz_deg[euler_axis(order, 0)] = outer(rng);
      angles.xyz_deg[euler_axis(order, 1)] = middle(rng);
      angles.xyz_deg[euler_axis(order, 2)] = outer(rng);
      // Away from gimbal lock the canonical branch (middle angle in [-90, 90],
      // others in [-180, 180]) is exactly the angles we started from.
      const EulerAngles back = round_trip(angles, order);
      EXPECT_TRUE(back.xyz_deg.isApprox(angles.xyz_deg, 1e-10))
          << euler_order_name(order) << ": " << angles.xyz_deg.transpose() << " -> "
          << back.xyz_deg.transpose();
    }
  }
}

TEST(QuaternionToEulerTest, NearGimbalLockInEveryOrder) {
  for (EulerOrder order : kOrders) {
    for (double mid : {89.9, -89.9}) {
      EulerAngles angles;
      angles.xyz_deg[euler_axis(order, 0)] = 40.0;
      angles.xyz_deg[euler_axis(order, 1)] = mid;
      angles.xyz_deg[euler_axis(order, 2)] = -65.0;
      const EulerAngles back = round_trip(angles, order);
      // cos(89.9 deg) = 1.7e-3 amplifies rounding by ~600: still far below 1e-6 degrees.
      EXPECT_TRUE((back.xyz_deg - angles.xyz_deg).cwiseAbs().maxCoeff() < 1e-6)
          << euler_order_name(order) << ": " << back.xyz_deg.transpose();
      EXPECT_LT(rotation_gap(euler_to_quaternion(back, order), euler_to_quaternion(angles, order)),
                1e-12);
    }
  }
}

TEST(QuaternionToEulerTest, AtGimbalLockTheRotationSurvives) {
  for (EulerOrder order : kOrders) {
    for (double mid : {90.0, -90.0}) {
      EulerAngles angles;
      angles.xyz_deg[euler_axis(order, 0)] = 25.0;
      angles.xyz_deg[euler_axis(order, 1)] = mid;
      angles.xyz_deg[euler_axis(order, 2)] = 70.0;
      const Eigen::Quaterniond q = euler_to_quaternion(angles, order);
      const EulerAngles back = round_trip(angles, order);
      // The outer angles are not unique at gimbal lock (only their sum or
      // difference is), so compare rotations, not angles.
      EXPECT_LT(rotation_gap(euler_to_quaternion(back, order), q), 1e-7) << euler_order_name(order);
      EXPECT_NEAR(std::abs(back.xyz_deg[euler_axis(order, 1)]), 90.0, 1e-5)
          << euler_order_name(order);
    }
  }
}

TEST(QuaternionToEulerTest, SignAndScaleOfTheQuaternionDoNotMatter) {
  const EulerAngles angles = deg(12, -34, 56);
  const Eigen::Quaterniond q = euler_to_quaternion(angles, EulerOrder::kYZX);
  Eigen::Quaterniond scaled;
  scaled.coeffs() = -2.0 * q.coeffs();  // same rotation as q
  const EulerAngles back = quaternion_to_euler(scaled, EulerOrder::kYZX);
  EXPECT_TRUE(back.xyz_deg.isApprox(angles.xyz_deg, 1e-12)) << back.xyz_deg.transpose();
}

TEST(QuaternionToEulerTest, PreviousKeepsAnOuterAngleCurveThrough180Unwrapped) {
  for (EulerOrder order : kOrders) {
    for (int position : {0, 2}) {
      const int axis = euler_axis(order, position);
      EulerAngles previous;
      bool first = true;
      for (double sweep = 165.0; sweep <= 200.0; sweep += 2.5) {
        EulerAngles angles = deg(10, 20, 30);
        angles.xyz_deg[axis] = sweep;
        const Eigen::Quaterniond q = euler_to_quaternion(angles, order);
        const EulerAngles back = quaternion_to_euler(q, order, first ? nullptr : &previous);
        // Without `previous` the 182.5 frame would come back as -177.5; with
        // it the curve keeps the authored values (all within [-180, 180] of
        // their neighbours and on the branch with middle angle 20).
        EXPECT_TRUE(back.xyz_deg.isApprox(angles.xyz_deg, 1e-10))
            << euler_order_name(order) << " axis " << axis << ": " << back.xyz_deg.transpose();
        previous = back;
        first = false;
      }
    }
  }
  // The plain decomposition does wrap, which is what makes `previous` necessary.
  const EulerAngles wrapped = quaternion_to_euler(
      euler_to_quaternion(deg(10, 20, 190), EulerOrder::kZXY), EulerOrder::kZXY);
  EXPECT_NEAR(wrapped.xyz_deg.z(), -170.0, 1e-10);
}

TEST(QuaternionToEulerTest, PreviousFollowsTheMiddleAngleOverGimbalLock) {
  // The middle angle sweeps 87.25 ... 92.75, stepping over 90 without hitting
  // it. Past 90 the canonical decomposition would switch branch (middle
  // 180 - v, outer angles + 180); the nearest-to-previous one does not.
  for (EulerOrder order : kOrders) {
    EulerAngles previous;
    bool first = true;
    for (double mid = 87.25; mid < 93.0; mid += 0.5) {
      EulerAngles angles;
      angles.xyz_deg[euler_axis(order, 0)] = 30.0;
      angles.xyz_deg[euler_axis(order, 1)] = mid;
      angles.xyz_deg[euler_axis(order, 2)] = -40.0;
      const EulerAngles back = quaternion_to_euler(euler_to_quaternion(angles, order), order,
                                                   first ? nullptr : &previous);
      EXPECT_TRUE((back.xyz_deg - angles.xyz_deg).cwiseAbs().maxCoeff() < 1e-6)
          << euler_order_name(order) << " mid " << mid << ": " << back.xyz_deg.transpose();
      previous = back;
      first = false;
    }
  }
}

TEST(UnwrapEulerTest, ShiftsByWholeTurnsTowardsPrevious) {
  // 350 is -10 + 360 (nearest 0: -10); -350 is 10 - 360 (nearest 0: 10);
  // 350 nearest 720 is 710 = 350 + 360.
  const EulerAngles out = unwrap_euler(deg(350, -350, 10), deg(0, 0, 720));
  EXPECT_DOUBLE_EQ(out.xyz_deg.x(), -10.0);
  EXPECT_DOUBLE_EQ(out.xyz_deg.y(), 10.0);
  EXPECT_DOUBLE_EQ(out.xyz_deg.z(), 730.0);  // 10 + 2 * 360 lies within 180 of 720
}

}  // namespace
}  // namespace motionsim
