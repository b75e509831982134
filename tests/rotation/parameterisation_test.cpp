#include "motionsim/rotation/parameterisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

constexpr double kPi = std::numbers::pi;

// A root and one child, both ZXY; the child optionally with a pre-rotation.
std::shared_ptr<const Skeleton> two_joint_skeleton(
    const Eigen::Quaterniond& child_pre_rotation = Eigen::Quaterniond::Identity()) {
  std::vector<JointDesc> joints(2);
  joints[0].name = "root";
  joints[1].name = "child";
  joints[1].parent = 0;
  joints[1].rest_offset = Eigen::Vector3d(0, 1, 0);
  joints[1].pre_rotation = child_pre_rotation;
  return std::make_shared<const Skeleton>(std::move(joints), "test");
}

EulerAngles deg(double x, double y, double z) {
  EulerAngles angles;
  angles.xyz_deg = Eigen::Vector3d(x, y, z);
  return angles;
}

Eigen::Quaterniond about_z(double angle_deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()));
}

// Motion whose joint 1 holds the given rotations (no Euler channels).
Motion motion_with_rotations(const std::vector<Eigen::Quaterniond>& rotations) {
  Motion motion(two_joint_skeleton(), 30.0, static_cast<int>(rotations.size()), false);
  for (std::size_t f = 0; f < rotations.size(); ++f)
    motion.rotation(static_cast<int>(f), 1) = rotations[f];
  return motion;
}

// A single-frame motion of joint 1 with the given authored Euler angles.
Motion one_pose(const EulerAngles& child) {
  Motion motion(two_joint_skeleton(), 30.0, 1, true);
  motion.set_euler(0, 1, child);
  return motion;
}

Eigen::RowVectorXd series_row(const Motion& motion, Parameterisation p, int joint = 1) {
  const int joints[] = {joint};
  Eigen::MatrixXd out;
  extract_series(motion, joints, p, out);
  EXPECT_EQ(out.rows(), motion.frame_count());
  EXPECT_EQ(out.cols(), parameterisation_dims(p));
  return out.row(0);
}

TEST(ParameterisationTest, NamesDimsAndAxes) {
  const int dims[] = {3, 4, 9, 3, 3};
  const char* names[] = {"euler", "quaternion", "matrix", "displacement", "logmap"};
  for (int i = 0; i < 5; ++i) {
    const Parameterisation p = kAllParameterisations[i];
    EXPECT_EQ(parameterisation_dims(p), dims[i]);
    EXPECT_EQ(parameterisation_name(p), names[i]);
    EXPECT_EQ(static_cast<int>(parameterisation_axes(p).size()), dims[i]);
  }
  EXPECT_EQ(parameterisation_axes(Parameterisation::kQuaternion)[0], "w");
  EXPECT_EQ(parameterisation_axes(Parameterisation::kMatrix)[5], "m12");
}

TEST(ParameterisationTest, EulerIsTheAuthoredChannelsInColumnOrder) {
  Motion motion(two_joint_skeleton(), 30.0, 3, true);
  for (int f = 0; f < 3; ++f) {
    motion.set_euler(f, 0, deg(f, 10 + f, 20 + f));
    motion.set_euler(f, 1, deg(100 + f, 200 + f, 300 + f));  // unwrapped values pass through
  }
  const int joints[] = {1, 0};
  Eigen::MatrixXd out;
  extract_series(motion, joints, Parameterisation::kEuler, out);
  ASSERT_EQ(out.rows(), 3);
  ASSERT_EQ(out.cols(), 6);
  for (int f = 0; f < 3; ++f) {
    // Column c is joint joints[c / 3], axis c % 3 (x, y, z).
    EXPECT_EQ(out(f, 0), 100 + f);
    EXPECT_EQ(out(f, 1), 200 + f);
    EXPECT_EQ(out(f, 2), 300 + f);
    EXPECT_EQ(out(f, 3), f);
    EXPECT_EQ(out(f, 4), 10 + f);
    EXPECT_EQ(out(f, 5), 20 + f);
  }
}

TEST(ParameterisationTest, EulerWithoutAuthoredAnglesIsIncompatible) {
  const Motion motion = motion_with_rotations({about_z(10)});
  const int joints[] = {1};
  Eigen::MatrixXd out;
  try {
    extract_series(motion, joints, Parameterisation::kEuler, out);
    FAIL() << "expected Error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::kIncompatible);
  }
  Eigen::MatrixXd out_b;
  const Motion with_euler = one_pose(deg(0, 0, 0));
  EXPECT_THROW(
      extract_pair_series(with_euler, joints, motion, joints, Parameterisation::kEuler, out, out_b),
      Error);
}

TEST(ParameterisationTest, BadJointListsThrow) {
  const Motion motion = one_pose(deg(0, 0, 0));
  Eigen::MatrixXd out;
  Eigen::MatrixXd out_b;
  const int out_of_range[] = {2};
  const int negative[] = {-1};
  EXPECT_THROW(extract_series(motion, out_of_range, Parameterisation::kMatrix, out), Error);
  EXPECT_THROW(extract_series(motion, negative, Parameterisation::kQuaternion, out), Error);
  const int one[] = {1};
  const int two[] = {0, 1};
  EXPECT_THROW(extract_pair_series(motion, one, motion, two, Parameterisation::kMatrix, out, out_b),
               Error);
}

TEST(ParameterisationTest, QuaternionOfAQuarterTurnAboutX) {
  // 90 about X: (cos 45, sin 45, 0, 0) in (w, x, y, z).
  const Eigen::RowVectorXd q = series_row(one_pose(deg(90, 0, 0)), Parameterisation::kQuaternion);
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(q.isApprox(Eigen::RowVector4d(h, h, 0, 0), 1e-15)) << q;
}

TEST(ParameterisationTest, MatrixIsRowMajor) {
  // Rz(90) = [[0,-1,0],[1,0,0],[0,0,1]]: columns are the images of X (to Y) and Y (to -X).
  const Eigen::RowVectorXd m = series_row(one_pose(deg(0, 0, 90)), Parameterisation::kMatrix);
  Eigen::RowVectorXd expected(9);
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_LT((m - expected).cwiseAbs().maxCoeff(), 1e-15) << m;
}

TEST(ParameterisationTest, DisplacementOfKnownRotations) {
  // Rz(90) turns +Y to -X; Rx(90) turns +Y to +Z; identity leaves it.
  EXPECT_LT((series_row(one_pose(deg(0, 0, 90)), Parameterisation::kDisplacement) -
             Eigen::RowVector3d(-1, 0, 0))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_LT((series_row(one_pose(deg(90, 0, 0)), Parameterisation::kDisplacement) -
             Eigen::RowVector3d(0, 0, 1))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_EQ(series_row(one_pose(deg(0, 0, 0)), Parameterisation::kDisplacement),
            Eigen::RowVector3d(0, 1, 0));
  // A rotation about Y (roll about the bone) leaves the displacement unchanged.
  EXPECT_LT((series_row(one_pose(deg(0, 77, 0)), Parameterisation::kDisplacement) -
             Eigen::RowVector3d(0, 1, 0))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

TEST(ParameterisationTest, SeriesIncludeThePreRotation) {
  // Pre-rotation 90 about X, authored angles zero: the full local rotation
  // is Rx(90), which takes +Y to +Z.
  const Eigen::Quaterniond pre(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()));
  Motion motion(two_joint_skeleton(pre), 30.0, 1, true);
  motion.set_euler(0, 1, deg(0, 0, 0));
  EXPECT_LT((series_row(motion, Parameterisation::kDisplacement) - Eigen::RowVector3d(0, 0, 1))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  // The Euler series stays the authored (zero) values.
  EXPECT_EQ(series_row(motion, Parameterisation::kEuler), Eigen::RowVector3d(0, 0, 0));
}

TEST(ParameterisationTest, LogMapOfKnownRotations) {
  // ln q = axis * angle / 2: 90 about Z -> (0, 0, pi/4); 120 about X -> (pi/3, 0, 0).
  EXPECT_LT((series_row(one_pose(deg(0, 0, 90)), Parameterisation::kLogmap) -
             Eigen::RowVector3d(0, 0, kPi / 4))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_LT((series_row(one_pose(deg(120, 0, 0)), Parameterisation::kLogmap) -
             Eigen::RowVector3d(kPi / 3, 0, 0))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  // Identity: w = 1 exactly, sinc(0) = 1, log = 0.
  EXPECT_EQ(series_row(one_pose(deg(0, 0, 0)), Parameterisation::kLogmap),
            Eigen::RowVector3d(0, 0, 0));
}

TEST(ParameterisationTest, LogMapIsAccurateForTinyAngles) {
  // 1e-9 rad about Y: w rounds to 1, where acos(w) would give 0 (or ~1e-8
  // for the next double below 1); the log must still be axis * 5e-10.
  const Eigen::Quaterniond tiny(Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitY()));
  const Motion motion = motion_with_rotations({tiny});
  const Eigen::RowVectorXd l = series_row(motion, Parameterisation::kLogmap);
  EXPECT_NEAR(l[1], 5e-10, 5e-10 * 1e-12);
  EXPECT_EQ(l[0], 0.0);
  EXPECT_EQ(l[2], 0.0);
}

TEST(ParameterisationTest, ColumnsAreJointMajorForEveryParameterisation) {
  Motion motion(two_joint_skeleton(), 30.0, 4, true);
  for (int f = 0; f < 4; ++f) {
    motion.set_euler(f, 0, deg(10.0 * f, 5, -3));
    motion.set_euler(f, 1, deg(-20, 7.0 * f, 40));
  }
  const int both[] = {0, 1};
  for (Parameterisation p : kAllParameterisations) {
    const int dims = parameterisation_dims(p);
    Eigen::MatrixXd all;
    extract_series(motion, both, p, all);
    ASSERT_EQ(all.cols(), 2 * dims);
    for (int j = 0; j < 2; ++j) {
      const int one[] = {j};
      Eigen::MatrixXd single;
      extract_series(motion, one, p, single);
      // Hemispherization is per joint, so each joint's block is its own extraction.
      EXPECT_EQ(all.middleCols(j * dims, dims), single)
          << parameterisation_name(p) << " joint " << j;
    }
  }
}

// Joint 1 turning about Z from 0 to 90 degrees over 31 frames, with every
// other frame stored as -q (the same rotation).
std::vector<Eigen::Quaterniond> alternating_signs(std::vector<Eigen::Quaterniond>* smooth) {
  std::vector<Eigen::Quaterniond> stored;
  for (int f = 0; f <= 30; ++f) {
    const Eigen::Quaterniond q = about_z(3.0 * f);
    smooth->push_back(q);
    Eigen::Quaterniond flipped = q;
    if (f % 2 == 1) flipped.coeffs() = -q.coeffs();
    stored.push_back(flipped);
  }
  return stored;
}

TEST(HemispherizationTest, AlternatingSignsComeOutSmooth) {
  std::vector<Eigen::Quaterniond> smooth;
  const Motion a = motion_with_rotations(alternating_signs(&smooth));
  const Motion b = motion_with_rotations(alternating_signs(&smooth));
  const int joints[] = {1};
  for (Parameterisation p : {Parameterisation::kQuaternion, Parameterisation::kLogmap}) {
    Eigen::MatrixXd out_a;
    Eigen::MatrixXd out_b;
    extract_pair_series(a, joints, b, joints, p, out_a, out_b);
    for (const Eigen::MatrixXd* out : {&out_a, &out_b}) {
      for (int f = 0; f <= 30; ++f) {
        // The mean of 0..90 degrees about Z has w > 0, so every sample is the
        // w > 0 representative (cos(t/2), 0, 0, sin(t/2)), log (0, 0, t/2).
        const double half = 1.5 * f * kPi / 180.0;
        if (p == Parameterisation::kQuaternion) {
          EXPECT_NEAR((*out)(f, 0), std::cos(half), 1e-15);
          EXPECT_NEAR((*out)(f, 3), std::sin(half), 1e-15);
        } else {
          EXPECT_NEAR((*out)(f, 2), half, 1e-15);
        }
        // Smooth: neighbours differ by at most one step (sin of 1.5 degrees, or 1.5 degrees for the
        // log).
        if (f > 0) {
          EXPECT_LT(((*out).row(f) - (*out).row(f - 1)).cwiseAbs().maxCoeff(), 0.027)
              << parameterisation_name(p) << " frame " << f;
        }
      }
    }
  }
  // The single-clip extraction hemispherizes too.
  Eigen::MatrixXd single;
  const int joint[] = {1};
  extract_series(a, joint, Parameterisation::kQuaternion, single);
  for (int f = 0; f <= 30; ++f) EXPECT_GT(single(f, 0), 0.7);  // cos(45 deg) at most
}

TEST(HemispherizationTest, PairMeanUsesBothClips) {
  // Clip a turns about Z over 0..120 degrees, clip b over 150..250. Alone,
  // b's mean rotation (200 about Z) has the w >= 0 representative
  // (cos 100 < 0 flipped) = -q(200), so b alone comes out as -q(t). Over the
  // pair the mean (circular mean of the angles) is near 121 degrees, whose
  // quaternion has half angle ~60.5; q(t) = (cos(t/2), 0, 0, sin(t/2)) has a
  // positive dot product cos(t/2 - 60.5) with it for every t in 0..250, so
  // both clips come out as +q(t).
  std::vector<Eigen::Quaterniond> rotations_a;
  std::vector<Eigen::Quaterniond> rotations_b;
  for (int f = 0; f <= 24; ++f) rotations_a.push_back(about_z(5.0 * f));
  for (int f = 0; f <= 20; ++f) {
    Eigen::Quaterniond q = about_z(150.0 + 5.0 * f);
    if (f % 3 == 0) q.coeffs() = -q.coeffs();  // signs as stored must not matter
    rotations_b.push_back(q);
  }
  const Motion a = motion_with_rotations(rotations_a);
  const Motion b = motion_with_rotations(rotations_b);
  const int joints[] = {1};

  Eigen::MatrixXd alone_b;
  extract_series(b, joints, Parameterisation::kQuaternion, alone_b);
  Eigen::MatrixXd pair_a;
  Eigen::MatrixXd pair_b;
  extract_pair_series(a, joints, b, joints, Parameterisation::kQuaternion, pair_a, pair_b);
  ASSERT_EQ(pair_a.rows(), 25);  // the clips may differ in length
  ASSERT_EQ(pair_b.rows(), 21);

  for (int f = 0; f <= 20; ++f) {
    const double half = (150.0 + 5.0 * f) / 2.0 * kPi / 180.0;
    EXPECT_NEAR(alone_b(f, 0), -std::cos(half), 1e-14) << f;
    EXPECT_NEAR(alone_b(f, 3), -std::sin(half), 1e-14) << f;
    EXPECT_NEAR(pair_b(f, 0), std::cos(half), 1e-14) << f;
    EXPECT_NEAR(pair_b(f, 3), std::sin(half), 1e-14) << f;
  }
  for (int f = 0; f <= 24; ++f) {
    const double half = 5.0 * f / 2.0 * kPi / 180.0;
    EXPECT_NEAR(pair_a(f, 0), std::cos(half), 1e-14) << f;
    EXPECT_NEAR(pair_a(f, 3), std::sin(half), 1e-14) << f;
  }

  // The log map follows the same hemisphere: (0, 0, t/2) for both clips.
  Eigen::MatrixXd log_a;
  Eigen::MatrixXd log_b;
  extract_pair_series(a, joints, b, joints, Parameterisation::kLogmap, log_a, log_b);
  EXPECT_NEAR(log_b(20, 2), 125.0 * kPi / 180.0, 1e-14);  // t = 250: half angle 125 degrees
  EXPECT_NEAR(log_a(24, 2), 60.0 * kPi / 180.0, 1e-14);   // t = 120
}

TEST(HemispherizationTest, NonHemisphereParameterisationsIgnoreTheSign) {
  // Matrix and displacement are the same for q and -q.
  const Motion plus = motion_with_rotations({about_z(40)});
  Eigen::Quaterniond negated = about_z(40);
  negated.coeffs() = -negated.coeffs();
  const Motion minus = motion_with_rotations({negated});
  for (Parameterisation p : {Parameterisation::kMatrix, Parameterisation::kDisplacement}) {
    EXPECT_LT((series_row(plus, p) - series_row(minus, p)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

}  // namespace
}  // namespace motionsim
