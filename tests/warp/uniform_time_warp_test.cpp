#include "motionsim/warp/uniform_time_warp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "motionsim/core/error.h"
#include "warp_test_motions.h"

namespace motionsim {
namespace {

using testing::make_wavy_motion;

void expect_same_frame(const Motion& a, int fa, const Motion& b, int fb) {
  for (int j = 0; j < a.joint_count(); ++j) {
    EXPECT_EQ(a.rotation(fa, j).coeffs(), b.rotation(fb, j).coeffs()) << "joint " << j;
    EXPECT_EQ(a.translation(fa, j), b.translation(fb, j)) << "joint " << j;
  }
}

TEST(UniformTimeWarp, ModeNames) {
  EXPECT_EQ(utw_mode_name(UtwMode::kEuler), "euler");
  EXPECT_EQ(parse_utw_mode("slerp"), UtwMode::kSlerp);
  EXPECT_EQ(parse_utw_mode("linear"), std::nullopt);
}

TEST(UniformTimeWarp, SameLengthIsIdentity) {
  const Motion m = make_wavy_motion(33, 4, 60.0);
  const Motion r = resample_uniform(m, 33);
  ASSERT_EQ(r.frame_count(), 33);
  EXPECT_EQ(r.fps(), 60.0);
  for (int f = 0; f < 33; ++f) expect_same_frame(m, f, r, f);
}

TEST(UniformTimeWarp, DoublingKeepsOriginalsAtEvenFrames) {
  // 2n - 1 frames: sample time i (n-1) / (2n-2) = i / 2, so even frames are
  // the originals exactly; fps doubles and the duration is kept.
  const Motion m = make_wavy_motion(21, 4, 30.0);
  const Motion r = resample_uniform(m, 41);
  ASSERT_EQ(r.frame_count(), 41);
  EXPECT_DOUBLE_EQ(r.fps(), 60.0);
  EXPECT_DOUBLE_EQ(r.duration_s(), m.duration_s());
  for (int f = 0; f < 21; ++f) expect_same_frame(m, f, r, 2 * f);
}

TEST(UniformTimeWarp, HalvingPicksEveryOtherFrame) {
  // 9 -> 5 frames: sample times 0, 2, 4, 6, 8.
  const Motion m = make_wavy_motion(9, 3);
  const Motion r = resample_uniform(m, 5);
  for (int f = 0; f < 5; ++f) expect_same_frame(m, 2 * f, r, f);
  EXPECT_DOUBLE_EQ(r.fps(), 60.0);
}

TEST(UniformTimeWarp, SlerpMidpointsAreHalfwayRotations) {
  // Frame f turns about Z by f^2 / 10 rad: the midpoint of frames f and f+1
  // is the turn by the mean angle (slerp of rotations about one axis).
  auto skeleton = testing::make_star_skeleton(2);
  Motion m(skeleton, 30.0, 6, false);
  for (int f = 0; f < 6; ++f) {
    m.rotation(f, 1) = Eigen::AngleAxisd(f * f / 10.0, Eigen::Vector3d::UnitZ());
    m.translation(f, 0) = Eigen::Vector3d(f, 2.0 * f, 0);
  }
  // The short arc: frame 3 stored as -q (same rotation, other hemisphere).
  m.rotation(3, 1).coeffs() *= -1.0;
  const Motion r = resample_uniform(m, 11);
  for (int f = 0; f < 5; ++f) {
    const double mid = (f * f + (f + 1) * (f + 1)) / 20.0;
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(mid, Eigen::Vector3d::UnitZ()));
    EXPECT_LT(r.rotation(2 * f + 1, 1).angularDistance(expected), 1e-12) << "frame " << f;
    // Translations linearly: halfway between (f, 2f) and (f+1, 2f+2).
    EXPECT_TRUE(
        r.translation(2 * f + 1, 0).isApprox(Eigen::Vector3d(f + 0.5, 2.0 * f + 1.0, 0), 1e-15));
  }
}

TEST(UniformTimeWarp, EulerModeRebuildsRotationsFromLinearChannels) {
  // Joint 1 has a pre-rotation and order XYZ (see make_star_skeleton).
  auto skeleton = testing::make_star_skeleton(3);
  Motion m(skeleton, 30.0, 3, true);
  const EulerAngles e0{Eigen::Vector3d(10, -20, 170)};
  const EulerAngles e1{Eigen::Vector3d(30, 40, 190)};  // unwrapped past 180
  const EulerAngles e2{Eigen::Vector3d(0, 0, 0)};
  for (int j = 0; j < 3; ++j) {
    m.set_euler(0, j, e0);
    m.set_euler(1, j, e1);
    m.set_euler(2, j, e2);
  }
  const Motion r = resample_uniform(m, 5, UtwMode::kEuler);
  ASSERT_TRUE(r.has_euler());
  // Frame 1 samples time 0.5: channels (20, 10, 180), the linear midpoint.
  const EulerAngles mid{Eigen::Vector3d(20, 10, 180)};
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(r.euler(1, j).xyz_deg.isApprox(mid.xyz_deg, 1e-15)) << j;
    const Eigen::Quaterniond expected =
        skeleton->pre_rotations()[j] * euler_to_quaternion(mid, skeleton->euler_orders()[j]);
    EXPECT_LT(r.rotation(1, j).angularDistance(expected), 1e-12) << j;
  }
  // Slerp mode keeps the Euler channels, also linearly resampled.
  const Motion s = resample_uniform(m, 5, UtwMode::kSlerp);
  ASSERT_TRUE(s.has_euler());
  EXPECT_TRUE(s.euler(1, 2).xyz_deg.isApprox(mid.xyz_deg, 1e-15));
}

TEST(UniformTimeWarp, EulerModeKeepsPostRotations) {
  // A joint with an FBX post-rotation: the rebuilt rotation is
  // pre * R(channels) * post^-1, with the post-rotation written out here.
  std::vector<JointDesc> joints = testing::make_star_skeleton(3)->descs();
  const Eigen::Quaterniond post(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  joints[1].post_rotation = post;
  auto skeleton = std::make_shared<const Skeleton>(std::move(joints));
  Motion m(skeleton, 30.0, 2, true);
  for (int j = 0; j < 3; ++j) {
    m.set_euler(0, j, EulerAngles{Eigen::Vector3d(0, 10, 20)});
    m.set_euler(1, j, EulerAngles{Eigen::Vector3d(40, 30, 60)});
  }
  const Motion r = resample_uniform(m, 3, UtwMode::kEuler);
  const EulerAngles mid{Eigen::Vector3d(20, 20, 40)};
  const Eigen::Quaterniond expected = skeleton->pre_rotations()[1] *
                                      euler_to_quaternion(mid, skeleton->euler_orders()[1]) *
                                      post.conjugate();
  EXPECT_LT(r.rotation(1, 1).angularDistance(expected), 1e-12);
}

TEST(UniformTimeWarp, Errors) {
  const Motion m = make_wavy_motion(4, 2);
  try {
    resample_uniform(m, 4, UtwMode::kEuler);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
  }
  try {
    resample_uniform(m, 0);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
  }
}

TEST(UniformTimeWarp, SingleFrames) {
  const Motion m = make_wavy_motion(7, 2);
  const Motion one = resample_uniform(m, 1);  // sample time 0
  expect_same_frame(m, 0, one, 0);
  const Motion still = resample_uniform(one, 4);  // every sample is frame 0
  for (int f = 0; f < 4; ++f) expect_same_frame(m, 0, still, f);
}

}  // namespace
}  // namespace motionsim
