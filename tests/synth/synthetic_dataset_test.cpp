#include "motionsim/synth/synthetic_dataset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "motionsim/core/error.h"
#include "synth_test_helpers.h"

namespace motionsim {
namespace {

SynthOptions small_options() {
  SynthOptions options;
  options.frames = 120;
  return options;
}

void expect_same_motion(const Motion& a, const Motion& b) {
  ASSERT_EQ(a.frame_count(), b.frame_count());
  for (std::size_t i = 0; i < a.all_euler().size(); ++i) {
    ASSERT_EQ(a.all_euler()[i].xyz_deg, b.all_euler()[i].xyz_deg) << i;
    ASSERT_EQ(a.all_translations()[i], b.all_translations()[i]) << i;
  }
}

TEST(SyntheticDataset, DefaultSetIsNineMovementsTimesThreeTakesInOrder) {
  // The eight base movements and WaveLow (docs/synth.md).
  const std::vector<SynthTake> takes = generate_synthetic_takes(SynthOptions{});
  ASSERT_EQ(takes.size(), 27u);
  EXPECT_EQ(takes[0].file_stem(), "Walk_01");
  EXPECT_EQ(takes[2].file_stem(), "Walk_03");
  EXPECT_EQ(takes[3].file_stem(), "Jog_01");
  EXPECT_EQ(takes[6].file_stem(), "ThreeJumps_01");
  EXPECT_EQ(takes[23].file_stem(), "Turn_03");
  EXPECT_EQ(takes[26].file_stem(), "WaveLow_03");
  for (const SynthTake& take : takes) {
    EXPECT_EQ(take.motion.fps(), 120.0);
    // 300 frames x U(0.85, 1.15), rounded.
    EXPECT_GE(take.motion.frame_count(), 255);
    EXPECT_LE(take.motion.frame_count(), 345);
    EXPECT_EQ(static_cast<int>(take.canonical_time_of_frame.size()), take.motion.frame_count());
    EXPECT_TRUE(take.motion.has_euler());
  }
}

TEST(SyntheticDataset, WithoutVariationTakesAreTheCanonicalMovement) {
  SynthOptions options = small_options();
  options.variation = SynthVariation::none();
  options.takes = 2;
  for (const SynthTake& take : generate_synthetic_takes(options)) {
    ASSERT_EQ(take.motion.frame_count(), options.frames);  // no length jitter
    for (int f = 0; f < options.frames; ++f) {
      const double u = static_cast<double>(f) / (options.frames - 1);  // identity time map
      EXPECT_NEAR(take.canonical_time_of_frame[f], u, 1e-15);
      const SynthPose pose = evaluate_synthetic_movement(take.movement, u);
      for (int j = 0; j < kHumanJointCount; ++j) {
        ASSERT_NEAR((take.motion.euler(f, j).xyz_deg - pose.joint[j].xyz_deg).norm(), 0.0, 1e-9);
      }
      // The Hips at the height that puts the lower foot on the floor.
      ASSERT_NEAR(take.motion.translation(f, 0).y(), root_height_cm(pose), 1e-9);
      ASSERT_NEAR(take.motion.translation(f, 0).z(), pose.root_cm.z(), 1e-9);
    }
  }
}

TEST(SyntheticDataset, GroundTruthTimeMapIsTheOneTheTakeWasSampledAt) {
  // Only the time warp and length on: frame f must show the canonical pose at
  // exactly canonical_time_of_frame[f].
  SynthOptions options = small_options();
  options.variation = SynthVariation::none();
  options.variation.time_warp = 1.0;
  options.variation.length_jitter = 0.15;
  for (const SynthTake& take : generate_synthetic_takes(options)) {
    bool warped = false;
    for (int f = 0; f < take.motion.frame_count(); ++f) {
      const double u = take.canonical_time_of_frame[f];
      warped =
          warped || std::abs(u - static_cast<double>(f) / (take.motion.frame_count() - 1)) > 1e-3;
      const SynthPose pose = evaluate_synthetic_movement(take.movement, u);
      for (int j = 0; j < kHumanJointCount; ++j) {
        ASSERT_NEAR((take.motion.euler(f, j).xyz_deg - pose.joint[j].xyz_deg).norm(), 0.0, 1e-9);
      }
    }
    EXPECT_TRUE(warped) << take.file_stem() << ": time map is uniform";
  }
}

TEST(SyntheticDataset, OffsetsAreTheRecordedOnes) {
  SynthOptions options = small_options();
  options.movements = 2;
  options.variation = SynthVariation::none();
  options.variation.offset_deg = 3.0;
  for (const SynthTake& take : generate_synthetic_takes(options)) {
    ASSERT_EQ(take.parameters.joint_offsets.size(), static_cast<std::size_t>(kHumanJointCount));
    for (int f = 0; f < take.motion.frame_count(); f += 7) {
      const SynthPose pose =
          evaluate_synthetic_movement(take.movement, take.canonical_time_of_frame[f]);
      for (int j = 0; j < kHumanJointCount; ++j) {
        const Eigen::Vector3d offset = take.parameters.joint_offsets[j].xyz_deg;
        EXPECT_LE(offset.cwiseAbs().maxCoeff(), 3.0);
        ASSERT_NEAR((take.motion.euler(f, j).xyz_deg - pose.joint[j].xyz_deg - offset).norm(), 0.0,
                    1e-9);
      }
    }
  }
}

TEST(SyntheticDataset, GammaKeepsTheOrderOfEveryCurve) {
  // Gamma is a monotone map of each normalised curve (paper, Figure 1): every
  // frame-to-frame rise or fall of the canonical curve stays a rise or fall.
  SynthOptions options = small_options();
  options.variation = SynthVariation::none();
  options.variation.gamma_max = 1.25;
  for (const SynthTake& take : generate_synthetic_takes(options)) {
    EXPECT_NE(take.parameters.gamma, 1.0);
    EXPECT_GE(take.parameters.gamma, 0.8 - 1e-12);
    EXPECT_LE(take.parameters.gamma, 1.25 + 1e-12);
    for (int f = 1; f < take.motion.frame_count(); ++f) {
      const SynthPose a =
          evaluate_synthetic_movement(take.movement, take.canonical_time_of_frame[f - 1]);
      const SynthPose b =
          evaluate_synthetic_movement(take.movement, take.canonical_time_of_frame[f]);
      for (int j = 0; j < kHumanJointCount; ++j) {
        for (int axis = 0; axis < 3; ++axis) {
          const double canonical_step = b.joint[j].xyz_deg[axis] - a.joint[j].xyz_deg[axis];
          const double take_step =
              take.motion.euler(f, j).xyz_deg[axis] - take.motion.euler(f - 1, j).xyz_deg[axis];
          if (std::abs(canonical_step) > 1e-6) {
            ASSERT_GT(canonical_step * take_step, 0.0)
                << take.file_stem() << " frame " << f << " joint " << j;
          }
        }
      }
    }
  }
}

TEST(SyntheticDataset, GroundTruthIsStrictlyIncreasingFromZeroToOne) {
  SynthOptions options = small_options();
  options.movements = kMaxSyntheticMovements;
  for (const SynthTake& take : generate_synthetic_takes(options)) {
    const std::vector<double>& c = take.canonical_time_of_frame;
    EXPECT_EQ(c.front(), 0.0);
    EXPECT_EQ(c.back(), 1.0);
    for (std::size_t f = 1; f < c.size(); ++f)
      ASSERT_GT(c[f], c[f - 1]) << take.file_stem() << " " << f;
    // The warp's slope c' stays within 1 +/- 0.35 w (0.35: the sum of the
    // coefficient bounds; w: the time-warp scale times the movement's
    // repeatability factor, at most 2).
    const double w = std::min(2.0, options.variation.time_warp *
                                       synthetic_movement_repeatability(take.movement).time_warp);
    const double n = static_cast<double>(c.size() - 1);
    for (std::size_t f = 1; f < c.size(); ++f) {
      ASSERT_GE((c[f] - c[f - 1]) * n, 1.0 - 0.35 * w - 1e-9);
      ASSERT_LE((c[f] - c[f - 1]) * n, 1.0 + 0.35 * w + 1e-9);
    }
  }
}

TEST(SyntheticDataset, SameSeedSameTakesOtherSeedOtherTakes) {
  const SynthOptions options = small_options();
  const std::vector<SynthTake> a = generate_synthetic_takes(options);
  const std::vector<SynthTake> b = generate_synthetic_takes(options);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    expect_same_motion(a[i].motion, b[i].motion);
    EXPECT_EQ(a[i].canonical_time_of_frame, b[i].canonical_time_of_frame);
  }
  SynthOptions other = options;
  other.seed = 2;
  const std::vector<SynthTake> c = generate_synthetic_takes(other);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NE(a[i].parameters.take_seed, c[i].parameters.take_seed);
    EXPECT_NE(a[i].motion.euler(0, 1).xyz_deg, c[i].motion.euler(0, 1).xyz_deg) << a[i].file_stem();
  }
}

TEST(SyntheticDataset, ATakeDoesNotDependOnHowManyWereAskedFor) {
  SynthOptions few = small_options();
  SynthOptions many = few;
  many.movements = 32;
  many.takes = 5;
  const SynthTake a = generate_synthetic_take(few, 2, 2);
  const SynthTake b = generate_synthetic_take(many, 2, 2);
  expect_same_motion(a.motion, b.motion);
  // And generate_synthetic_take agrees with the batch.
  expect_same_motion(generate_synthetic_takes(few)[2 * 3 + 1].motion, a.motion);
}

TEST(SyntheticDataset, BadOptionsAreUsageErrors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<SynthOptions> bad;
  for (const int m : {0, 33}) bad.push_back(SynthOptions{}), bad.back().movements = m;
  for (const int t : {0, kMaxSyntheticTakes + 1})
    bad.push_back(SynthOptions{}), bad.back().takes = t;
  for (const int f : {9, 100001}) bad.push_back(SynthOptions{}), bad.back().frames = f;
  for (const double fps : {0.0, -1.0, 1000.5, nan})
    bad.push_back(SynthOptions{}), bad.back().fps = fps;
  bad.push_back(SynthOptions{}), bad.back().variation.gamma_max = 0.5;
  bad.push_back(SynthOptions{}), bad.back().variation.noise_max_deg = nan;
  for (const SynthOptions& options : bad) {
    try {
      validate_synth_options(options);
      ADD_FAILURE() << "accepted movements " << options.movements << " takes " << options.takes
                    << " frames " << options.frames << " fps " << options.fps;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    }
  }
  SynthOptions edge;
  edge.movements = 32;
  edge.takes = kMaxSyntheticTakes;
  edge.frames = 10;
  edge.fps = 1000.0;
  EXPECT_NO_THROW(validate_synth_options(edge));
}

TEST(SyntheticDataset, TakesOfOneMovementAreNearerThanTakesOfAnother) {
  // Mean angular distance over the eight paper joints after uniform time
  // warping: on average same-movement pairs must be much nearer, and each
  // take's nearest other take must be of its own movement (all of the 24
  // default takes; of the 96 takes of 32 movements at least 90%, since some
  // variants share most of the measured joints, e.g. TurnWave and Wave).
  SynthOptions options;
  for (const int movements : {8, 32}) {
    options.movements = movements;
    const std::vector<SynthTake> takes = generate_synthetic_takes(options);
    const std::size_t n = takes.size();
    std::vector<std::vector<double>> d(n, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        d[i][j] = d[j][i] = testing::mean_angular_distance_deg(takes[i].motion, takes[j].motion);
      }
    }
    double same = 0, different = 0;
    int same_count = 0, different_count = 0, nearest_right = 0;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t nearest = i == 0 ? 1 : 0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        if (d[i][j] < d[i][nearest]) nearest = j;
        const bool same_movement = takes[i].movement == takes[j].movement;
        (same_movement ? same : different) += d[i][j];
        ++(same_movement ? same_count : different_count);
      }
      if (takes[nearest].movement == takes[i].movement) ++nearest_right;
      if (movements == 8) {
        EXPECT_EQ(takes[nearest].movement, takes[i].movement)
            << takes[i].file_stem() << " is nearest " << takes[nearest].file_stem();
      }
    }
    EXPECT_GE(nearest_right, static_cast<int>(std::ceil(0.9 * static_cast<double>(n))));
    same /= same_count;
    different /= different_count;
    EXPECT_LT(same * 2.0, different)
        << movements << " movements: same " << same << " different " << different;
  }
}

}  // namespace
}  // namespace motionsim

namespace motionsim {
namespace {

TEST(SyntheticDataset, HingeChannelsAreExactlyZeroInEveryTakeAndTheOthersMove) {
  // Elbows: Z locked; knees: Y and Z locked (as on the BCU rig). Every
  // transform is on by default, yet those channels stay exactly 0.
  SynthOptions options;
  options.movements = kMaxSyntheticMovements;
  options.frames = 80;
  for (const SynthTake& take : generate_synthetic_takes(options)) {
    for (const HumanJoint joint : {HumanJoint::kLeftForeArm, HumanJoint::kRightForeArm,
                                   HumanJoint::kLeftLeg, HumanJoint::kRightLeg}) {
      const int j = static_cast<int>(joint);
      for (int axis = 0; axis < 3; ++axis) {
        double lo = 1e300, hi = -1e300;
        for (int f = 0; f < take.motion.frame_count(); ++f) {
          const double x = take.motion.euler(f, j).xyz_deg[axis];
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
        if (is_locked_human_channel(j, axis)) {
          ASSERT_EQ(lo, 0.0) << take.file_stem() << " joint " << j << " axis " << axis;
          ASSERT_EQ(hi, 0.0) << take.file_stem() << " joint " << j << " axis " << axis;
          EXPECT_EQ(take.parameters.joint_offsets[j].xyz_deg[axis], 0.0);
        } else {
          EXPECT_GT(hi - lo, 1.0) << take.file_stem() << " joint " << j << " axis " << axis;
        }
      }
    }
  }
}

TEST(SyntheticDataset, DriftAloneIsSmoothAndOfTheRequestedSize) {
  // Only drift on: take minus canonical pose at the same canonical time is
  // the drift curve. Its RMS over frames is drift_deg x the movement's
  // repeatability on average (x 0.25 on the trunk); being a sum of four
  // low sines it changes little from one frame to the next.
  SynthOptions options;
  options.movements = kBaseMovementCount;
  options.takes = 4;
  options.variation = SynthVariation::none();
  options.variation.drift_deg = 4.0;
  double limb_sum = 0.0, trunk_sum = 0.0;
  int limb_count = 0, trunk_count = 0;
  for (const SynthTake& take : generate_synthetic_takes(options)) {
    const double expected = 4.0 * synthetic_movement_repeatability(take.movement).drift;
    EXPECT_DOUBLE_EQ(take.parameters.drift_deg, expected);
    for (const auto& [joint, trunk] :
         {std::pair{HumanJoint::kLeftArm, false}, std::pair{HumanJoint::kRightUpLeg, false},
          std::pair{HumanJoint::kSpine1, true}}) {
      const int j = static_cast<int>(joint);
      for (int axis = 0; axis < 3; ++axis) {
        double square = 0.0, previous = 0.0, largest_step = 0.0;
        for (int f = 0; f < take.motion.frame_count(); ++f) {
          const SynthPose pose =
              evaluate_synthetic_movement(take.movement, take.canonical_time_of_frame[f]);
          const double d = take.motion.euler(f, j).xyz_deg[axis] - pose.joint[j].xyz_deg[axis];
          square += d * d;
          if (f > 0) largest_step = std::max(largest_step, std::abs(d - previous));
          previous = d;
        }
        // White noise of that size would step by about 1.1 x expected.
        EXPECT_LT(largest_step, 0.15 * expected) << take.file_stem();
        const double rms_ratio = std::sqrt(square / take.motion.frame_count()) / expected;
        (trunk ? trunk_sum : limb_sum) += rms_ratio;
        ++(trunk ? trunk_count : limb_count);
      }
    }
  }
  // 8 movements x 4 takes x 6 limb channels: the mean ratio is near 1.
  EXPECT_NEAR(limb_sum / limb_count, 1.0, 0.25);
  EXPECT_NEAR(trunk_sum / trunk_count, 0.25, 0.08);
}

}  // namespace
}  // namespace motionsim
