#include "motionsim/distance/distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim {
namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;

Quaterniond about(const Vector3d& axis, double angle_rad) {
  return Quaterniond(AngleAxisd(angle_rad, axis));
}

// Global positions of every joint of a clip, frame-major.
std::vector<Vector3d> global_positions(const Motion& motion) {
  std::vector<int> joints;
  for (int j = 0; j < motion.joint_count(); ++j) joints.push_back(j);
  std::vector<Vector3d> out(static_cast<std::size_t>(motion.frame_count()) * joints.size());
  compute_global_joint_positions(motion, joints, out);
  return out;
}

TEST(AngularDistance, QuarterAndHalfTurnsAboutX) {
  const Quaterniond identity = Quaterniond::Identity();
  // 90 degrees: |q.r| = cos(45 deg), (2/pi) * acos(cos(pi/4)) = (2/pi)(pi/4) = 0.5.
  EXPECT_NEAR(angular_distance(identity, about(Vector3d::UnitX(), std::numbers::pi / 2)), 0.5,
              1e-15);
  // 180 degrees: |q.r| = cos(90 deg) = 0, (2/pi) * (pi/2) = 1.
  EXPECT_NEAR(angular_distance(identity, about(Vector3d::UnitX(), std::numbers::pi)), 1.0, 1e-15);
  // Same rotation: 0 exactly.
  EXPECT_EQ(angular_distance(identity, identity), 0.0);
}

TEST(AngularDistance, SignOfTheQuaternionDoesNotMatter) {
  const Quaterniond q = about(Vector3d(1, 2, 3).normalized(), 0.8);
  const Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  // q and -q are one rotation: |q.(-q)| = 1.
  EXPECT_EQ(angular_distance(q, minus_q), 0.0);
  // Symmetric, and depends only on the relative rotation (0.6 rad apart -> 0.6 / pi).
  const Quaterniond r = q * about(Vector3d::UnitZ(), 0.6);
  EXPECT_NEAR(angular_distance(q, r), 0.6 / std::numbers::pi, 1e-12);
  EXPECT_EQ(angular_distance(q, r), angular_distance(r, q));
}

TEST(AngularDistance, NanIsNotZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(angular_distance(Quaterniond::Identity(), Quaterniond(nan, 0, 0, 0))));
}

TEST(AngularDistance, TotalsPerJointAndPerFrame) {
  // Two frames, two joints. Joint 0 is 90 deg off in both frames (0.5 each),
  // joint 1 is 180 deg off in frame 1 only (1.0): totals 1.0 and 1.0.
  const Quaterniond i = Quaterniond::Identity();
  const std::vector<Quaterniond> a = {i, i, i, i};
  const std::vector<Quaterniond> b = {about(Vector3d::UnitX(), std::numbers::pi / 2), i,
                                      about(Vector3d::UnitX(), std::numbers::pi / 2),
                                      about(Vector3d::UnitY(), std::numbers::pi)};
  std::vector<double> per_joint(2);
  EXPECT_NEAR(angular_distance_total(a, b, 2, per_joint), 2.0, 1e-14);
  EXPECT_NEAR(per_joint[0], 1.0, 1e-14);
  EXPECT_NEAR(per_joint[1], 1.0, 1e-14);
  // The per-frame kernel (DTW's cost) gives the inner sum: frame 1 = 0.5 + 1.
  EXPECT_NEAR(angular_frame_distance(std::span(a).subspan(2, 2), std::span(b).subspan(2, 2)), 1.5,
              1e-14);
}

TEST(PositionDistance, KnownOffsets) {
  // Joint 0 is off by (3, 4, 0) in both frames (|.| = 5 each), joint 1 by
  // (0, 0, 2) in frame 1 only: totals 10 and 2.
  const std::vector<Vector3d> a = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  const std::vector<Vector3d> b = {{3, 4, 0}, {1, 0, 0}, {3, 5, 0}, {1, 1, 2}};
  std::vector<double> per_joint(2);
  EXPECT_DOUBLE_EQ(position_distance_total(a, b, 2, per_joint), 12.0);
  EXPECT_DOUBLE_EQ(per_joint[0], 10.0);
  EXPECT_DOUBLE_EQ(per_joint[1], 2.0);
  EXPECT_DOUBLE_EQ(position_frame_distance(std::span(a).subspan(2, 2), std::span(b).subspan(2, 2)),
                   7.0);
}

TEST(VelocityDistance, ConstantOffsetIsZeroAndConstantSpeedIsCounted) {
  // b = a + constant: the frame-to-frame changes are equal, distance 0.
  const std::vector<Vector3d> a = {{0, 0, 0}, {1, 2, 0}, {3, 3, 1}, {2, 0, 5}};
  std::vector<Vector3d> b = a;
  for (Vector3d& p : b) p += Vector3d(10, -4, 7);
  EXPECT_NEAR(velocity_distance_total(a, b, 1), 0.0, 1e-12);
  // a moves by (0, 3, 4) per frame, c stands still: each of the 3 changes
  // differs by |(0, 3, 4)| = 5, total 15 over frames - 1 = 3 terms.
  const std::vector<Vector3d> moving = {{0, 0, 0}, {0, 3, 4}, {0, 6, 8}, {0, 9, 12}};
  const std::vector<Vector3d> still(4, Vector3d(1, 1, 1));
  std::vector<double> per_joint(1);
  EXPECT_DOUBLE_EQ(velocity_distance_total(moving, still, 1, per_joint), 15.0);
  EXPECT_DOUBLE_EQ(per_joint[0], 15.0);
  // A single frame has no velocity.
  EXPECT_EQ(velocity_distance_total(std::span(moving).first(1), std::span(still).first(1), 1), 0.0);
}

TEST(GroundPlaneFit, RecoversAKnownRotationAndTranslation) {
  // a = T b with T = rotation of 0.7 rad about Y, then (2, 0, -3): the fit
  // must return exactly that T (up to rounding).
  const std::vector<Vector3d> b = {{1, 0, 0}, {0, 2, 1}, {-1, 1, 3}, {2, 5, -2}, {0.5, -1, 0.25}};
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(2, 0, -3) * AngleAxisd(0.7, Vector3d::UnitY());
  std::vector<Vector3d> a;
  for (const Vector3d& p : b) a.push_back(truth * p);
  const GroundPlaneTransform fit = fit_ground_plane(a, b);
  EXPECT_NEAR(fit.theta_rad, 0.7, 1e-12);
  EXPECT_NEAR(fit.x0, 2.0, 1e-12);
  EXPECT_NEAR(fit.z0, -3.0, 1e-12);
  EXPECT_TRUE(fit.isometry().isApprox(truth, 1e-12));
}

TEST(GroundPlaneFit, IdenticalCloudsGiveTheIdentity) {
  const std::vector<Vector3d> a = {{1, 0, 0}, {0, 2, 1}, {-1, 1, 3}};
  const GroundPlaneTransform fit = fit_ground_plane(a, a);
  // Every term of the closed form cancels exactly: theta = atan2(0, +) = 0.
  EXPECT_EQ(fit.theta_rad, 0.0);
  EXPECT_EQ(fit.x0, 0.0);
  EXPECT_EQ(fit.z0, 0.0);
  EXPECT_THROW(fit_ground_plane({}, {}), Error);
}

TEST(PointCloudDistance, RigidGroundPlaneMotionIsRemoved) {
  const Motion clip = testing::walking_clip(40);
  const Eigen::Isometry3d move =
      Eigen::Translation3d(50, 0, -20) * AngleAxisd(1.1, Vector3d::UnitY());
  const std::vector<Vector3d> a = global_positions(clip);
  const std::vector<Vector3d> b = global_positions(testing::moved_clip(clip, move));
  // Every window of b is the same rigid ground-plane move of a's window,
  // which the fit undoes: distance 0 up to rounding.
  EXPECT_NEAR(point_cloud_distance_total(a, b, clip.joint_count()), 0.0, 1e-9);
  // The global positions themselves did move (guards against a no-op copy).
  EXPECT_GT(position_distance_total(a, b, clip.joint_count()), 1.0);
}

TEST(PointCloudDistance, RotationAboutXIsNotRemoved) {
  const Motion clip = testing::walking_clip(40);
  const Eigen::Isometry3d tilt(AngleAxisd(0.4, Vector3d::UnitX()));
  const std::vector<Vector3d> a = global_positions(clip);
  const std::vector<Vector3d> b = global_positions(testing::moved_clip(clip, tilt));
  // The fit only turns about the vertical: a tilt stays as a distance.
  EXPECT_GT(point_cloud_distance_total(a, b, clip.joint_count()), 1.0);
}

TEST(PointCloudDistance, VerticalOffsetCountsEveryPointOfTheClampedWindow) {
  // b = a + (0, 1, 0): the ground-plane fit is the identity (the x, z
  // coordinates agree exactly) and every point is 1 away. Each of the 5
  // frames' clouds has 2 joints x 7 frames (clamped at the ends) = 14
  // points: total 5 * 14 = 70, each joint 5 * 7 = 35.
  const std::vector<Vector3d> a = {{0, 0, 0}, {1, 0, 2}, {0, 1, 1}, {2, 0, 1}, {1, 1, 1},
                                   {3, 0, 0}, {1, 2, 1}, {4, 1, 0}, {2, 2, 2}, {5, 0, 1}};
  std::vector<Vector3d> b = a;
  for (Vector3d& p : b) p.y() += 1.0;
  std::vector<double> per_joint(2);
  EXPECT_DOUBLE_EQ(point_cloud_distance_total(a, b, 2, per_joint), 70.0);
  EXPECT_DOUBLE_EQ(per_joint[0], 35.0);
  EXPECT_DOUBLE_EQ(per_joint[1], 35.0);
  // With no neighbours, each frame's cloud is its 2 joints: total 5 * 2 = 10.
  EXPECT_DOUBLE_EQ(point_cloud_distance_total(a, b, 2, {}, 0), 10.0);
}

TEST(Distances, SelfDistanceIsExactlyZero) {
  const Motion clip = testing::walking_clip(25);
  const std::vector<Vector3d> p = global_positions(clip);
  const int m = clip.joint_count();
  EXPECT_EQ(position_distance_total(p, p, m), 0.0);
  EXPECT_EQ(velocity_distance_total(p, p, m), 0.0);
  EXPECT_EQ(point_cloud_distance_total(p, p, m), 0.0);
  std::vector<Quaterniond> q;
  for (const Quaterniond& r : clip.all_rotations()) q.push_back(r.normalized());
  EXPECT_EQ(angular_distance_total(q, q, m), 0.0);
}

TEST(Distances, SymmetricInTheirArguments) {
  const Motion x = testing::walking_clip(30, 0.0);
  const Motion y = testing::walking_clip(30, 0.9);
  const std::vector<Vector3d> px = global_positions(x), py = global_positions(y);
  const int m = x.joint_count();
  EXPECT_NEAR(position_distance_total(px, py, m), position_distance_total(py, px, m), 1e-9);
  EXPECT_NEAR(velocity_distance_total(px, py, m), velocity_distance_total(py, px, m), 1e-9);
  // The best fit of b onto a is the inverse of the best fit of a onto b, and
  // rigid moves keep distances, so the point cloud distance is symmetric too.
  EXPECT_NEAR(point_cloud_distance_total(px, py, m), point_cloud_distance_total(py, px, m), 1e-6);
}

TEST(Distances, MismatchedArraysAreIncompatible) {
  const std::vector<Vector3d> three(3), four(4);
  // The code of the Error thrown, or nothing when the call returns.
  const auto code_of = [](auto&& call) -> std::optional<ErrorKind> {
    try {
      call();
    } catch (const Error& e) {
      return e.kind();
    }
    return std::nullopt;
  };
  EXPECT_EQ(code_of([&] { position_distance_total(three, four, 1); }), ErrorKind::kIncompatible);
  // 3 samples are not whole frames of 2 joints.
  EXPECT_EQ(code_of([&] { velocity_distance_total(three, three, 2); }), ErrorKind::kIncompatible);
  EXPECT_EQ(code_of([&] { point_cloud_distance_total(three, three, 0); }),
            ErrorKind::kIncompatible);
  std::vector<double> wrong_size(2);
  EXPECT_EQ(code_of([&] { position_distance_total(three, three, 1, wrong_size); }),
            ErrorKind::kIncompatible);
  EXPECT_EQ(code_of([&] { point_cloud_distance_total(three, three, 1, {}, -1); }),
            ErrorKind::kInvalidArgument);
}

}  // namespace
}  // namespace motionsim
