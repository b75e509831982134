// Measuring how takes vary (eval/variation.h): the estimators on series
// with known answers, and the whole measurement on synthetic takes whose
// transforms are known because they were switched on one at a time.
#include "motionsim/eval/variation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "motionsim/core/error.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

using testing::TempDir;

TEST(SmoothingResidualNoise, ZeroForPolynomialsUpToCubic) {
  // The quadratic Savitzky-Golay smoother reproduces polynomials of degree
  // <= 3 at the window centre (odd terms cancel by symmetry), so the
  // residual, and the estimate, is 0 up to rounding.
  std::vector<double> x;
  for (int i = 0; i < 200; ++i) {
    const double t = i / 200.0;
    x.push_back(3.0 - 40.0 * t + 25.0 * t * t + 60.0 * t * t * t);
  }
  EXPECT_NEAR(smoothing_residual_noise(x), 0.0, 1e-9);
  EXPECT_EQ(smoothing_residual_noise(std::vector<double>(10, 1.0)), 0.0);  // too short
}

TEST(SmoothingResidualNoise, RecoversTheDeviationOfWhiteNoiseOnASmoothCurve) {
  // Residual of white noise s: normal with variance s^2 (1 - w0), w0 =
  // 267/1287; the median-based estimate undoes both factors.
  std::mt19937_64 engine(7);
  std::normal_distribution<double> normal(0.0, 0.25);
  std::vector<double> x;
  for (int i = 0; i < 40000; ++i) x.push_back(10.0 * std::sin(i / 300.0) + normal(engine));
  EXPECT_NEAR(smoothing_residual_noise(x), 0.25, 0.25 * 0.03);
}

TEST(FitGamma, RecoversTheExponentOfAPowerMap) {
  std::vector<double> a, t;
  for (int i = 0; i <= 300; ++i) {
    const double x = 0.5 - 0.5 * std::cos(i / 300.0 * 6.283185307179586);  // 0..1..0
    a.push_back(5.0 + 30.0 * x);                                           // any offset and scale
    t.push_back(-2.0 + 12.0 * std::pow(x, 1.4));
  }
  EXPECT_NEAR(fit_gamma(a, t), 1.4, 1e-6);
  EXPECT_NEAR(fit_gamma(t, a), 1.0 / 1.4, 1e-6);
}

// Three takes per movement, written and grouped as `motionsim measure` does.
VariationReport measure_synthetic(const SynthVariation& variation, int movements = 2) {
  TempDir dir;
  SynthOptions options;
  options.movements = movements;
  options.frames = 160;
  options.variation = variation;
  write_synthetic_dataset(options, dir.path().string());
  return measure_variation(group_takes(collect_take_files({dir.path().string()})));
}

TEST(MeasureVariation, IdenticalTakesDifferInNothingAndDtwRecoversEveryFrame) {
  const VariationReport report = measure_synthetic(SynthVariation::none());
  EXPECT_EQ(report.take_count, 6);
  EXPECT_NEAR(report.offset_rms_deg, 0.0, 1e-5);  // BVH keeps 6 decimals
  EXPECT_NEAR(report.amplitude_log_rms, 0.0, 1e-5);
  EXPECT_NEAR(report.gamma_log_rms, 0.0, 1e-4);
  EXPECT_NEAR(report.residual_rms_deg, 0.0, 1e-4);
  // What the smoother leaves of the motion itself at 160 frames: the
  // estimator's floor, far below real capture noise (0.07 degrees).
  EXPECT_LT(report.noise_deg, 0.01);
  EXPECT_EQ(report.length_log_sd, 0.0);
  EXPECT_EQ(report.path_rms_deviation, 0.0);
  ASSERT_TRUE(report.warp_recovery.has_value());
  EXPECT_DOUBLE_EQ(*report.warp_recovery, 1.0);
  for (const MovementTiming& m : report.movements) EXPECT_EQ(m.length_ratio, 1.0);
}

TEST(MeasureVariation, FindsTheHingesLockedInEveryTake) {
  const VariationReport report = measure_synthetic(SynthOptions{}.variation);
  ASSERT_EQ(report.joints.size(), 8u);
  for (const JointVariation& joint : report.joints) {
    const bool elbow = joint.name == "lelbow" || joint.name == "relbow";
    const bool knee = joint.name == "lknee" || joint.name == "rknee";
    for (int axis = 0; axis < 3; ++axis) {
      const bool locked = (elbow && axis == 2) || (knee && axis != 0);
      EXPECT_EQ(joint.axes[axis].locked_takes, locked ? 6 : 0) << joint.name << " axis " << axis;
      if (locked) {
        EXPECT_EQ(joint.axes[axis].range_deg, 0.0);
      }
    }
    if (elbow) {
      EXPECT_EQ(joint.euler_order, "XZY");
    }
    EXPECT_GT(joint.variance_share, 0.0);
  }
}

TEST(MeasureVariation, OffsetsAloneAreMeasuredAsOffsets) {
  // Offsets U(-o, o) per take and channel: the difference of two takes has
  // variance 2 o^2 / 3. The shapes do not change, but DTW by pose now slips
  // by a few frames where the motion is slow (offsets move the nearest pose),
  // which leaves a little amplitude, gamma and residual.
  SynthVariation variation = SynthVariation::none();
  variation.offset_deg = 6.0;
  const VariationReport report = measure_synthetic(variation, 4);
  EXPECT_NEAR(report.offset_rms_deg, 6.0 * std::sqrt(2.0 / 3.0), 1.2);
  EXPECT_LT(report.amplitude_log_rms, 0.03);
  EXPECT_LT(report.gamma_log_rms, 0.08);
  EXPECT_LT(report.residual_rms_deg, 1.5);
}

TEST(MeasureVariation, NoiseAloneIsMeasuredAsNoise) {
  SynthVariation variation = SynthVariation::none();
  variation.noise_min_deg = variation.noise_max_deg = 0.4;
  const VariationReport report = measure_synthetic(variation);
  EXPECT_NEAR(report.noise_deg, 0.4, 0.04);
}

TEST(MeasureVariation, TimingAloneMovesTheDtwPathOffTheDiagonal) {
  SynthVariation variation = SynthVariation::none();
  variation.length_jitter = 0.15;
  variation.time_warp = 1.0;
  const VariationReport report = measure_synthetic(variation);
  EXPECT_GT(report.path_rms_deviation, 0.005);
  EXPECT_GT(report.length_ratio_median, 1.0);
  ASSERT_TRUE(report.warp_recovery.has_value());
  EXPECT_GT(*report.warp_recovery, 0.9);  // poses match exactly at matching canonical times
}

TEST(MeasureVariation, NeedsAMovement) {
  try {
    measure_variation(TakeGrouping{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
  }
}

}  // namespace
}  // namespace motionsim
