// DTW on two takes of one movement recovers their ground-truth relative
// warp. Built only once warp/dynamic_time_warp.cpp exists (CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>

#include "motionsim/synth/synthetic_dataset.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "synth_test_helpers.h"

namespace motionsim {
namespace {

// For each base movement, warps take 1 and take 3 onto take 2 and returns,
// per pair, the fraction of target frames whose DTW input frame lies within
// 3 frames (at 120 fps) of the truth c_A^-1(c_B(j)).
std::vector<double> fractions_within_3_frames(const SynthOptions& options) {
  const std::vector<SynthTake> takes = generate_synthetic_takes(options);
  std::vector<double> out;
  for (int m = 0; m < kBaseMovementCount; ++m) {
    const SynthTake& target = takes[m * 3 + 1];
    for (const int input_index : {m * 3, m * 3 + 2}) {
      const SynthTake& input = takes[input_index];
      const JointPairing joints =
          pair_joints(input.motion.skeleton(), target.motion.skeleton(), JointSelection{"paper"});
      const DtwResult dtw = dynamic_time_warp(input.motion, target.motion, joints);
      const std::vector<double> truth =
          testing::relative_warp(input.canonical_time_of_frame, target.canonical_time_of_frame);
      EXPECT_EQ(dtw.input_frame_of_target.size(), truth.size());
      int close = 0;
      for (std::size_t j = 0; j < truth.size(); ++j) {
        if (std::abs(dtw.input_frame_of_target[j] - truth[j]) <= 3.0) ++close;
      }
      out.push_back(static_cast<double>(close) / static_cast<double>(truth.size()));
    }
  }
  return out;
}

TEST(SynthDtw, RecoversTheGroundTruthWarpWhenOnlyTimingAndNoiseVary) {
  // Timing (length and time warp) and noise on, pose transforms off: the
  // poses of the two takes then match exactly at matching canonical times,
  // so DTW must find the ground truth on >= 90% of frames of every pair.
  SynthOptions options;
  const SynthVariation defaults = options.variation;
  options.variation = SynthVariation::none();
  options.variation.length_jitter = defaults.length_jitter;
  options.variation.time_warp = defaults.time_warp;
  options.variation.noise_min_deg = defaults.noise_min_deg;
  options.variation.noise_max_deg = defaults.noise_max_deg;
  const std::vector<double> fractions = fractions_within_3_frames(options);
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    EXPECT_GE(fractions[i], 0.9) << synthetic_movement_name(static_cast<int>(i / 2)) << " pair "
                                 << i % 2;
  }
}

TEST(SynthDtw, MostlyRecoversTheGroundTruthWarpWithFullVariation) {
  // With offsets, amplitude, gamma and drift the nearest pose in time is no
  // longer the one at the same canonical instant (the paper's point about
  // distance metrics), so DTW by pose drifts from the truth where a
  // movement is slow or its takes differ most (Turn, Squat). `motionsim
  // measure` on the default set: 0.83 over all six ordered pairs per
  // movement, from 0.67 (Turn) to 0.98 (Jog); docs/synth.md.
  const std::vector<double> fractions = fractions_within_3_frames(SynthOptions{});
  double mean = 0.0;
  for (const double f : fractions) mean += f / static_cast<double>(fractions.size());
  EXPECT_GE(mean, 0.75);
}

}  // namespace
}  // namespace motionsim
