#include "motionsim/synth/movement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

constexpr int kHips = static_cast<int>(HumanJoint::kHips);

TEST(SyntheticMovement, BaseNamesAndUniqueVariantNames) {
  const std::vector<std::string> base = {"Walk", "Jog",  "ThreeJumps", "Squat",
                                         "Kick", "Wave", "Reach",      "Turn"};
  for (int m = 0; m < kBaseMovementCount; ++m) EXPECT_EQ(synthetic_movement_name(m), base[m]);
  std::set<std::string> names;
  for (int m = 0; m < kMaxSyntheticMovements; ++m) names.insert(synthetic_movement_name(m));
  EXPECT_EQ(static_cast<int>(names.size()), kMaxSyntheticMovements);
}

TEST(SyntheticMovement, IndexOutsideRangeIsAUsageError) {
  for (const int bad : {-1, kMaxSyntheticMovements}) {
    try {
      evaluate_synthetic_movement(bad, 0.5);
      FAIL() << "no error for movement " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    }
  }
}

TEST(SyntheticMovement, EveryMovementIsContinuousAndFinite) {
  // A step of 1/2000 of the clip (0.15 frames of a 300-frame take) should
  // move no channel by more than a few degrees; a jump in a curve (a bad
  // repetition seam, a wrong mirror) would show as a large step.
  constexpr int kSteps = 2000;
  for (int m = 0; m < kMaxSyntheticMovements; ++m) {
    SynthPose previous = evaluate_synthetic_movement(m, 0.0);
    double largest = 0.0;
    for (int i = 1; i <= kSteps; ++i) {
      const SynthPose pose = evaluate_synthetic_movement(m, static_cast<double>(i) / kSteps);
      for (int j = 0; j < kHumanJointCount; ++j) {
        ASSERT_TRUE(pose.joint[j].xyz_deg.allFinite());
        largest = std::max(
            largest, (pose.joint[j].xyz_deg - previous.joint[j].xyz_deg).cwiseAbs().maxCoeff());
      }
      EXPECT_LT((pose.root_cm - previous.root_cm).norm(), 5.0)
          << synthetic_movement_name(m) << " at " << i;
      previous = pose;
    }
    EXPECT_LT(largest, 8.0) << synthetic_movement_name(m);
  }
}

TEST(SyntheticMovement, MovementsActuallyMove) {
  // Every movement has some channel travelling at least 40 degrees.
  for (int m = 0; m < kMaxSyntheticMovements; ++m) {
    double range = 0.0;
    for (int j = 1; j < kHumanJointCount; ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        double lo = 1e9, hi = -1e9;
        for (int i = 0; i <= 200; ++i) {
          const double x = evaluate_synthetic_movement(m, i / 200.0).joint[j].xyz_deg[axis];
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        range = std::max(range, hi - lo);
      }
    }
    EXPECT_GT(range, 40.0) << synthetic_movement_name(m);
  }
}

TEST(SyntheticMovement, RootTravelOfWalkTurnAndThreeJumps) {
  // Walk: 2 cycles of 130 cm; the speed ripple -2 sin(2p) vanishes at whole cycles.
  EXPECT_NEAR(evaluate_synthetic_movement(0, 1.0).root_cm.z() -
                  evaluate_synthetic_movement(0, 0.0).root_cm.z(),
              260.0, 1e-9);
  // Jog: 3 cycles of 240 cm.
  EXPECT_NEAR(evaluate_synthetic_movement(1, 1.0).root_cm.z(), 720.0, 1e-9);
  // ThreeJumps: the jump three times in a row; each flight parabola peaks at
  // 45 cm at local time 0.54 (u = (k + 0.54) / 3), zero on the ground, and
  // the 40 cm forward travel of each jump accumulates.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(evaluate_synthetic_movement(2, (k + 0.54) / 3).root_cm.y(), 45.0, 1e-9) << k;
    EXPECT_EQ(evaluate_synthetic_movement(2, (k + 0.2) / 3).root_cm.y(), 0.0) << k;
  }
  EXPECT_NEAR(evaluate_synthetic_movement(2, 1.0).root_cm.z() -
                  evaluate_synthetic_movement(2, 0.0).root_cm.z(),
              120.0, 1e-9);
  // Turn: the pelvis yaws a half turn to the left (smoothstep ends at u = 0.92).
  EXPECT_NEAR(evaluate_synthetic_movement(7, 1.0).joint[kHips].xyz_deg.y(), 180.0, 1e-9);
  EXPECT_NEAR(evaluate_synthetic_movement(7, 0.0).joint[kHips].xyz_deg.y(), 0.0, 1e-9);
}

TEST(SyntheticMovement, TwiceVariantsRepeatTheBaseAndAccumulateTravel) {
  // WalkFast (16) = Walk at twice the rate: WalkFast(u) = Walk(2u mod 1) with
  // one walk's travel added in the second half.
  const SynthPose fast = evaluate_synthetic_movement(16, 0.7);
  const SynthPose walk = evaluate_synthetic_movement(0, 0.4);
  for (int j = 0; j < kHumanJointCount; ++j) {
    EXPECT_NEAR((fast.joint[j].xyz_deg - walk.joint[j].xyz_deg).norm(), 0.0, 1e-9) << j;
  }
  EXPECT_NEAR(fast.root_cm.z(), walk.root_cm.z() + 260.0, 1e-9);
  // TurnFull (21): two half turns make a full one.
  EXPECT_NEAR(evaluate_synthetic_movement(21, 1.0).joint[kHips].xyz_deg.y(), 360.0, 1e-9);
}

TEST(SyntheticMovement, MirroredVariantSwapsSidesAndNegatesYZ) {
  // KickLeft (12) mirrors Kick (4): its left leg does what Kick's right leg does.
  for (const double u : {0.1, 0.42, 0.7}) {
    const SynthPose kick = evaluate_synthetic_movement(4, u);
    const SynthPose left = evaluate_synthetic_movement(12, u);
    for (const auto& [l, r] : {std::pair{HumanJoint::kLeftUpLeg, HumanJoint::kRightUpLeg},
                               std::pair{HumanJoint::kLeftArm, HumanJoint::kRightArm}}) {
      const Eigen::Vector3d a = kick.joint[static_cast<int>(r)].xyz_deg;
      const Eigen::Vector3d b = left.joint[static_cast<int>(l)].xyz_deg;
      EXPECT_DOUBLE_EQ(b.x(), a.x());
      EXPECT_DOUBLE_EQ(b.y(), -a.y());
      EXPECT_DOUBLE_EQ(b.z(), -a.z());
    }
    EXPECT_DOUBLE_EQ(left.root_cm.x(), -kick.root_cm.x());
  }
}

TEST(SyntheticMovement, CombinedVariantTakesLowerAndUpperBody) {
  // SquatReach (11): legs and root of Squat, arms and spine of Reach.
  const SynthPose combo = evaluate_synthetic_movement(11, 0.5);
  const SynthPose squat = evaluate_synthetic_movement(3, 0.5);
  const SynthPose reach = evaluate_synthetic_movement(6, 0.5);
  EXPECT_EQ(combo.joint[static_cast<int>(HumanJoint::kLeftLeg)].xyz_deg,
            squat.joint[static_cast<int>(HumanJoint::kLeftLeg)].xyz_deg);
  EXPECT_EQ(combo.joint[kHips].xyz_deg, squat.joint[kHips].xyz_deg);
  EXPECT_EQ(combo.root_cm, squat.root_cm);
  EXPECT_EQ(combo.joint[static_cast<int>(HumanJoint::kRightForeArm)].xyz_deg,
            reach.joint[static_cast<int>(HumanJoint::kRightForeArm)].xyz_deg);
  EXPECT_EQ(combo.joint[static_cast<int>(HumanJoint::kSpine1)].xyz_deg,
            reach.joint[static_cast<int>(HumanJoint::kSpine1)].xyz_deg);
}

TEST(SyntheticMovement, WaveLowIsWaveInALowerStance) {
  // WaveLow (8): every curve of Wave, with the hips flexed 25 degrees more
  // (-X), the knees 35 more (+X) and the ankles dorsiflexed the difference,
  // 10 degrees (-X), so the feet stay flat; the Hips sit lower.
  EXPECT_EQ(synthetic_movement_name(8), "WaveLow");
  for (const double u : {0.0, 0.3, 0.77, 1.0}) {
    const SynthPose wave = evaluate_synthetic_movement(5, u);
    const SynthPose low = evaluate_synthetic_movement(8, u);
    for (int j = 0; j < kHumanJointCount; ++j) {
      Eigen::Vector3d expected = wave.joint[j].xyz_deg;
      switch (static_cast<HumanJoint>(j)) {
        case HumanJoint::kLeftUpLeg:
        case HumanJoint::kRightUpLeg:
          expected.x() -= 25.0;
          break;
        case HumanJoint::kLeftLeg:
        case HumanJoint::kRightLeg:
          expected.x() += 35.0;
          break;
        case HumanJoint::kLeftFoot:
        case HumanJoint::kRightFoot:
          expected.x() -= 10.0;
          break;
        default:
          break;
      }
      EXPECT_NEAR((low.joint[j].xyz_deg - expected).norm(), 0.0, 1e-12) << j << " at " << u;
    }
    EXPECT_EQ(low.root_cm, wave.root_cm);
    EXPECT_LT(root_height_cm(low), root_height_cm(wave) - 5.0) << u;
  }
}

TEST(SyntheticMovement, RootHeightOfTheRestPoseIsTheLegLength) {
  // All angles zero: the balls of the feet are 3 + 43 + 42 + 6 = 94 cm below
  // the Hips and the heel point (6 cm under the ankle) equally low.
  SynthPose rest;
  EXPECT_NEAR(root_height_cm(rest), kHumanStandingHipHeightCm, 1e-12);
  rest.root_cm.y() = 10.0;  // flight adds on top
  EXPECT_NEAR(root_height_cm(rest), kHumanStandingHipHeightCm + 10.0, 1e-12);
}

TEST(SyntheticMovement, RootHeightDropsInTheSquat) {
  // Both knees bent with the thigh horizontal and the shin vertical: hips
  // 3 + 42 + 6 = 51 cm above the floor (the thigh no longer adds height).
  SynthPose pose;
  for (const HumanJoint up : {HumanJoint::kLeftUpLeg, HumanJoint::kRightUpLeg}) {
    pose.joint[static_cast<int>(up)].xyz_deg.x() = -90;     // hip flexed 90
    pose.joint[static_cast<int>(up) + 1].xyz_deg.x() = 90;  // knee flexed 90
  }
  EXPECT_NEAR(root_height_cm(pose), 51.0, 1e-9);
}

}  // namespace
}  // namespace motionsim
