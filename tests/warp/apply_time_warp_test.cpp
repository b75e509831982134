#include <gtest/gtest.h>

#include <sstream>

#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "support/test_data.h"
#include "warp_test_motions.h"

namespace motionsim {
namespace {

TEST(ApplyTimeWarp, CopiesTheMatchedInputFrames) {
  const Motion input = testing::make_wavy_motion(5, 4, 120.0);
  DtwResult warp;
  warp.input_frame_of_target = {0, 0, 1, 3, 4, 4};
  const Motion out = apply_time_warp(input, warp, 30.0);
  ASSERT_EQ(out.frame_count(), 6);
  EXPECT_EQ(out.fps(), 30.0);
  EXPECT_EQ(out.skeleton_ptr(), input.skeleton_ptr());
  for (int f = 0; f < 6; ++f) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(out.rotation(f, j).coeffs(),
                input.rotation(warp.input_frame_of_target[f], j).coeffs());
      EXPECT_EQ(out.translation(f, j),
                input.translation(warp.input_frame_of_target[f], j));  // root included
    }
  }
}

TEST(ApplyTimeWarp, CopiesEulerValues) {
  auto skeleton = testing::make_star_skeleton(2);
  Motion input(skeleton, 60.0, 3, true);
  for (int f = 0; f < 3; ++f) input.set_euler(f, 1, EulerAngles{Eigen::Vector3d(f, 10.0 * f, 0)});
  DtwResult warp;
  warp.input_frame_of_target = {2, 2, 1};
  const Motion out = apply_time_warp(input, warp, 60.0);
  ASSERT_TRUE(out.has_euler());
  EXPECT_EQ(out.euler(0, 1).xyz_deg, Eigen::Vector3d(2, 20, 0));
  EXPECT_EQ(out.euler(2, 1).xyz_deg, Eigen::Vector3d(1, 10, 0));
}

TEST(ApplyTimeWarp, FirstMatchedInputFrameWins) {
  // Cost matrix whose optimal path holds target frame 1 against input frames
  // 1 and 2 (both 0-cost, hand-checked: the path is (0,0) (1,1) (2,1) (3,2)).
  Eigen::MatrixXd c(4, 3);
  c << 0, 5, 5,  //
      5, 0, 5,   //
      5, 0, 5,   //
      5, 5, 0;
  const DtwResult warp = dtw_from_cost_matrix(c);
  ASSERT_EQ(warp.path, (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}, {2, 1}, {3, 2}}));
  EXPECT_EQ(warp.input_frame_of_target, (std::vector<int>{0, 1, 3}));
}

TEST(ApplyTimeWarp, RefusesFramesTheInputLacks) {
  const Motion input = testing::make_wavy_motion(3, 2);
  DtwResult warp;
  warp.input_frame_of_target = {0, 3};
  EXPECT_THROW(apply_time_warp(input, warp, 30.0), Error);
  warp.input_frame_of_target = {};
  EXPECT_THROW(apply_time_warp(input, warp, 30.0), Error);
}

TEST(ApplyTimeWarp, PathCsv) {
  // x = [1,2,3] onto y = [1,2,2,3]: path (0,0) (1,1) (1,2) (2,3), written as
  // target_frame,input_frame in path order.
  Eigen::MatrixXd c(3, 4);
  c << 0, 1, 1, 2,  //
      1, 0, 0, 1,   //
      2, 1, 1, 0;
  std::ostringstream out;
  write_warp_path_csv(dtw_from_cost_matrix(c), out);
  EXPECT_EQ(out.str(), "target_frame,input_frame\n0,0\n1,1\n2,1\n3,2\n");
}

TEST(ApplyTimeWarp, AlignedClipWrittenAsBvhReloadsWithTheTargetLength) {
  const Motion input = testing::make_wavy_motion(40, 4, 120.0);
  const Motion target = testing::make_wavy_motion(55, 4, 100.0);
  const DtwResult warp = dynamic_time_warp(input, target, testing::pair_all(input.skeleton()));
  const Motion aligned = apply_time_warp(input, warp, target.fps());
  testing::TempDir dir;
  const std::string path = dir.file("aligned.bvh");
  try {
    write_bvh_file(aligned, path);
  } catch (const Error& e) {
    if (std::string(e.what()).find("not available yet") != std::string::npos) {
      GTEST_SKIP() << "the BVH writer is not in this build yet: " << e.what();
    }
    throw;
  }
  const Motion back = read_bvh_file(path);
  EXPECT_EQ(back.frame_count(), 55);
  EXPECT_NEAR(back.fps(), 100.0, 1e-9);
  // The reloaded clip is the aligned one (BVH keeps rotations to 1e-9).
  for (int f = 0; f < 55; f += 9) {
    EXPECT_LT(back.rotation(f, 2).angularDistance(aligned.rotation(f, 2)), 1e-6) << f;
  }
}

}  // namespace
}  // namespace motionsim
