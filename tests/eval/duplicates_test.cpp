// The duplicate check: channel by channel within its documented tolerances
// (hand-made motions perturbed by known amounts on either side of each
// tolerance), and on the 48 BCU takes exactly the pair the data's README
// names.

#include "motionsim/eval/duplicates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "motionsim/io/load.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

// Three joints, 20 frames, Euler channels and the rotations they give, and
// a moving root translation.
Motion wavy_motion() {
  std::vector<JointDesc> joints(3);
  joints[0].name = "Hips";
  joints[1].name = "Spine";
  joints[1].parent = 0;
  joints[1].rest_offset = {0.0, 10.0, 0.0};
  joints[2].name = "Head";
  joints[2].parent = 1;
  joints[2].rest_offset = {0.0, 12.0, 1.0};
  Motion motion(std::make_shared<const Skeleton>(std::move(joints), "test"), 120.0, 20, true);
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j = 0; j < motion.joint_count(); ++j) {
      EulerAngles e;
      e.xyz_deg =
          Eigen::Vector3d(30.0 * std::sin(0.1 * f + j), 20.0 * std::cos(0.07 * f * (j + 1)), 0.0);
      motion.set_euler(f, j, e);
    }
    motion.translation(f, 0) = Eigen::Vector3d(0.5 * f, 90.0 + std::sin(0.2 * f), -0.25 * f);
  }
  return motion;
}

TEST(SameMotionData, ACopyIsTheSame) {
  const Motion a = wavy_motion();
  EXPECT_TRUE(same_motion_data(a, a.clone()));
}

TEST(SameMotionData, RoundingNoiseAndSignedZerosAreTheSame) {
  const Motion a = wavy_motion();
  Motion b = a.clone();
  // The locked third axis: -0 against +0, and 1e-15 degrees of noise on
  // another frame (as the BCU re-exports carry).
  b.euler(3, 1).xyz_deg.z() = -0.0;
  b.euler(4, 1).xyz_deg.z() = 1e-15;
  b.rotation(5, 2).coeffs() *= 1.0 + 1e-15;  // a quaternion a rounding away
  b.translation(6, 0).x() += 1e-12;
  EXPECT_TRUE(same_motion_data(a, b));
}

TEST(SameMotionData, QuaternionSignDoesNotMatter) {
  const Motion a = wavy_motion();
  Motion b = a.clone();
  b.rotation(7, 1).coeffs() = -b.rotation(7, 1).coeffs();
  EXPECT_TRUE(same_motion_data(a, b));
}

TEST(SameMotionData, EachChannelAgainstItsTolerance) {
  const Motion a = wavy_motion();
  const DuplicateTolerance tolerance;
  struct Case {
    const char* what;
    void (*perturb)(Motion&, double);
    double limit;
  };
  const Case cases[] = {
      {"euler", [](Motion& m, double d) { m.euler(10, 2).xyz_deg.y() += d; }, tolerance.euler_deg},
      {"quaternion", [](Motion& m, double d) { m.rotation(11, 1).coeffs().x() += d; },
       tolerance.quaternion},
      {"translation", [](Motion& m, double d) { m.translation(12, 0).z() += d; },
       tolerance.translation_cm},
  };
  for (const Case& c : cases) {
    for (double sign : {1.0, -1.0}) {
      Motion inside = a.clone();
      c.perturb(inside, sign * 0.5 * c.limit);
      EXPECT_TRUE(same_motion_data(a, inside)) << c.what << " " << sign;
      Motion outside = a.clone();
      c.perturb(outside, sign * 2.0 * c.limit);
      EXPECT_FALSE(same_motion_data(a, outside)) << c.what << " " << sign;
    }
  }
  // A tolerance passed in is used.
  Motion b = a.clone();
  b.translation(0, 0).y() += 1e-3;
  EXPECT_FALSE(same_motion_data(a, b));
  DuplicateTolerance loose;
  loose.translation_cm = 1e-2;
  EXPECT_TRUE(same_motion_data(a, b, loose));
}

TEST(SameMotionData, NaNAndShapesDiffer) {
  const Motion a = wavy_motion();
  Motion nan = a.clone();
  nan.euler(2, 0).xyz_deg.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(same_motion_data(nan, nan));
  Motion nan_rotation = a.clone();
  nan_rotation.rotation(2, 0).coeffs().w() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(same_motion_data(nan_rotation, nan_rotation));
  Motion shorter(a.skeleton_ptr(), 120.0, 19, true);
  EXPECT_FALSE(same_motion_data(a, shorter));
  Motion no_euler(a.skeleton_ptr(), 120.0, 20, false);
  for (int f = 0; f < 20; ++f) {
    for (int j = 0; j < 3; ++j) {
      no_euler.rotation(f, j) = a.rotation(f, j);
      no_euler.translation(f, j) = a.translation(f, j);
    }
  }
  EXPECT_FALSE(same_motion_data(a, no_euler));
}

TEST(MotionDataHash, EqualForMotionsWithinToleranceDifferentForOtherShapes) {
  const Motion a = wavy_motion();
  Motion noisy = a.clone();
  noisy.euler(4, 1).xyz_deg.z() = 1e-15;
  noisy.rotation(7, 1).coeffs() = -noisy.rotation(7, 1).coeffs();
  EXPECT_EQ(motion_data_hash(a), motion_data_hash(noisy));
  EXPECT_NE(motion_data_hash(a), motion_data_hash(Motion(a.skeleton_ptr(), 120.0, 19, true)));
  EXPECT_NE(motion_data_hash(a), motion_data_hash(Motion(a.skeleton_ptr(), 120.0, 20, false)));
}

TEST(FindDuplicateMotions, PairsInIndexOrder) {
  const Motion a = wavy_motion();
  Motion b = a.clone();
  b.euler(0, 0).xyz_deg.x() += 1.0;
  const Motion a2 = a.clone();
  const Motion b2 = b.clone();
  const Motion a3 = a.clone();
  const std::vector<const Motion*> motions = {&a, &b, &a2, &b2, &a3};
  const std::vector<std::pair<int, int>> expected = {{0, 2}, {0, 4}, {1, 3}, {2, 4}};
  EXPECT_EQ(find_duplicate_motions(motions), expected);
  EXPECT_TRUE(find_duplicate_motions({}).empty());
}

TEST(FindDuplicateMotions, OnTheBcuTakesOnlyAllFours02And03) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::vector<std::filesystem::path> files = bcu_fbx_files();
  ASSERT_EQ(files.size(), 48u);
  std::vector<std::unique_ptr<Motion>> takes;
  std::vector<const Motion*> pointers;
  for (const auto& file : files) {
    takes.push_back(std::make_unique<Motion>(load_motion(file.string())));
    pointers.push_back(takes.back().get());
  }
  const std::vector<std::pair<int, int>> duplicates = find_duplicate_motions(pointers);
  ASSERT_EQ(duplicates.size(), 1u);
  EXPECT_EQ(files[duplicates[0].first].stem(), "All_Fours_02");
  EXPECT_EQ(files[duplicates[0].second].stem(), "All_Fours_03");
}

}  // namespace
}  // namespace motionsim::testing
