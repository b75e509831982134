#include "motionsim/metrics/scoring_clip.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <optional>
#include <string>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/skeleton/forward_kinematics.h"

namespace motionsim {
namespace {

JointPairing paper_pairing(const Motion& a, const Motion& b) {
  return pair_joints(a.skeleton(), b.skeleton(), JointSelection{"paper"});
}

ScoringClip shared_clip(const Motion& motion, std::span<const Metric> metrics = Metric::all()) {
  const JointPairing own = paper_pairing(motion, motion);
  return ScoringClip(motion, own.a, own.root_a, metrics);
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every metric of PairScorer with the ScoringClips equals the plain
// PairScorer's, score and per-joint values, bit for bit.
void expect_same_scores(const Motion& a, const Motion& b, const ScoringClip* shared_a,
                        const ScoringClip* shared_b, const std::string& what) {
  PairScorer plain(a, b, paper_pairing(a, b));
  PairScorer with_shared(a, b, paper_pairing(a, b), shared_a, shared_b);
  for (const Metric& metric : Metric::all()) {
    const MetricScore expected = plain.score(metric);
    const MetricScore got = with_shared.score(metric);
    EXPECT_EQ(bits(got.score), bits(expected.score)) << what << " " << metric.name();
    ASSERT_EQ(got.per_joint.size(), expected.per_joint.size()) << what << " " << metric.name();
    for (std::size_t j = 0; j < got.per_joint.size(); ++j) {
      EXPECT_EQ(bits(got.per_joint[j]), bits(expected.per_joint[j]))
          << what << " " << metric.name() << " joint " << j;
    }
  }
}

// A clip whose left shoulder (LeftArm) turns about X through [from, to]
// degrees over the clip, on top of the walking motion of the other joints.
Motion sweeping_clip(int frames, double from, double to, double phase) {
  Motion motion = testing::walking_clip(frames, phase);
  const int arm = *motion.skeleton().find("LeftArm");
  for (int f = 0; f < frames; ++f) {
    EulerAngles angles;
    angles.xyz_deg =
        Eigen::Vector3d(from + (to - from) * f / (frames - 1), 5.0 * std::sin(0.1 * f), 0.0);
    motion.set_euler(f, arm, angles);
  }
  return motion;
}

TEST(ScoringClip, HoldsWhatEachSideWouldComputeAlone) {
  const Motion clip = testing::walking_clip(90, 0.4);
  const ScoringClip shared = shared_clip(clip);
  const JointPairing own = paper_pairing(clip, clip);
  for (Parameterisation p : kAllParameterisations) {
    Eigen::MatrixXd expected;
    extract_series(clip, own.a, p, expected);
    ASSERT_NE(shared.series(p), nullptr);
    EXPECT_TRUE(*shared.series(p) == expected) << parameterisation_name(p);
    ASSERT_EQ(shared.ranked(p)->size(), static_cast<std::size_t>(expected.cols()));
    EXPECT_TRUE(shared.has_orders(p));
    const std::size_t rows = static_cast<std::size_t>(expected.rows());
    for (Eigen::Index c = 0; c < expected.cols(); ++c) {
      const RankedSeries ranked = rank_series({expected.col(c).data(), rows}, true);
      EXPECT_EQ((*shared.ranked(p))[static_cast<std::size_t>(c)].order, ranked.order);
    }
  }
  EXPECT_EQ(shared.rotations().size(), 90u * 8u);
  std::vector<Eigen::Vector3d> relative(90 * 8), global(90 * 8);
  compute_root_relative_positions(clip, own.root_a, own.a, relative);
  compute_global_joint_positions(clip, own.a, global);
  EXPECT_EQ(shared.relative_positions(), relative);
  EXPECT_EQ(shared.global_positions(), global);
}

TEST(ScoringClip, OnlyWhatTheMetricsNeed) {
  const Motion clip = testing::walking_clip(30);
  const std::vector<Metric> metrics = {*Metric::parse("pearson-matrix"), *Metric::parse("angular")};
  const ScoringClip shared = shared_clip(clip, metrics);
  EXPECT_NE(shared.series(Parameterisation::kMatrix), nullptr);
  EXPECT_FALSE(shared.has_orders(Parameterisation::kMatrix));
  EXPECT_EQ(shared.series(Parameterisation::kEuler), nullptr);
  EXPECT_TRUE(shared.own_hemisphere_axes().empty());
  EXPECT_FALSE(shared.rotations().empty());
  EXPECT_TRUE(shared.relative_positions().empty());
  EXPECT_TRUE(shared.global_positions().empty());
}

TEST(ScoringClip, PairScoresAreThePlainScorersBitForBit) {
  const Motion a = testing::walking_clip(120, 0.0);
  const Motion b = testing::walking_clip(120, 1.3);
  const ScoringClip shared_a = shared_clip(a), shared_b = shared_clip(b);
  expect_same_scores(a, b, &shared_a, &shared_b, "both shared");
  expect_same_scores(a, b, &shared_a, nullptr, "a shared");
  expect_same_scores(a, b, nullptr, &shared_b, "b shared");
  expect_same_scores(a, a, &shared_a, &shared_a, "self");
}

TEST(ScoringClip, JointsWhoseHemisphereDiffersInThePairAreRecomputed) {
  // a's arm turns through [-100, 170] degrees, b's through [100, 350]: each
  // clip's own mean keeps all its frames in one hemisphere, but the pair's
  // mean lies between, so some frames of each clip change sides. The pair
  // series must be those of extract_pair_series, not the clips' own.
  const Motion a = sweeping_clip(150, -100.0, 170.0, 0.0);
  const Motion b = sweeping_clip(150, 100.0, 350.0, 0.7);
  const ScoringClip shared_a = shared_clip(a), shared_b = shared_clip(b);
  const JointPairing joints = paper_pairing(a, b);
  const std::vector<Eigen::Vector4d> pair_axes = pair_hemisphere_axes(a, joints.a, b, joints.b);
  int split = 0;
  for (int i = 0; i < joints.size(); ++i) {
    split += !same_hemisphere(shared_a.track(), i, shared_a.own_hemisphere_axes()[i], pair_axes[i]);
    split += !same_hemisphere(shared_b.track(), i, shared_b.own_hemisphere_axes()[i], pair_axes[i]);
  }
  ASSERT_GT(split, 0) << "the test clips must exercise a hemisphere change";
  expect_same_scores(a, b, &shared_a, &shared_b, "both shared, split hemispheres");
  expect_same_scores(a, b, &shared_a, nullptr, "a shared, split hemispheres");
  expect_same_scores(a, b, nullptr, &shared_b, "b shared, split hemispheres");
}

TEST(ScoringClip, EachMetricAloneOrInAnyOrderScoresTheSame) {
  // A scorer keeps each column's range and order for the next metric (a
  // Pearson's range is extended with the order a Kendall asks for later):
  // one metric alone, all in order and all in reverse give the same bits.
  const Motion a = testing::walking_clip(100, 0.4);
  const Motion b = testing::walking_clip(100, 2.1);
  const ScoringClip shared_b = shared_clip(b);
  const std::span<const Metric> all = Metric::all();
  for (const ScoringClip* shared : {static_cast<const ScoringClip*>(nullptr), &shared_b}) {
    PairScorer forward(a, b, paper_pairing(a, b), nullptr, shared);
    PairScorer backward(a, b, paper_pairing(a, b), nullptr, shared);
    std::vector<double> reverse(all.size());
    for (std::size_t m = all.size(); m-- > 0;) reverse[m] = backward.score(all[m]).score;
    for (std::size_t m = 0; m < all.size(); ++m) {
      PairScorer alone(a, b, paper_pairing(a, b), nullptr, shared);
      const double expected = alone.score(all[m]).score;
      const std::string what = all[m].name() + (shared ? " shared" : " plain");
      EXPECT_EQ(bits(forward.score(all[m]).score), bits(expected)) << what;
      EXPECT_EQ(bits(reverse[m]), bits(expected)) << what;
    }
  }
}

TEST(ScoringClip, APartlyPreparedClipStillGivesEveryScore) {
  const Motion a = testing::walking_clip(80, 0.2);
  const Motion b = testing::walking_clip(80, 2.0);
  const std::vector<Metric> some = {*Metric::parse("pearson-logmap"), *Metric::parse("position")};
  const ScoringClip partial_a = shared_clip(a, some), full_b = shared_clip(b);
  expect_same_scores(a, b, &partial_a, &full_b, "partial a");
}

TEST(ScoringClip, OfAnotherClipOrOtherJointsIsAUsageError) {
  const Motion a = testing::walking_clip(40, 0.0);
  const Motion b = testing::walking_clip(40, 1.0);
  const Motion a_copy = a.clone();
  const ScoringClip of_copy = shared_clip(a_copy);
  const JointPairing own = paper_pairing(a, a);
  const ScoringClip fewer_joints(a, std::vector<int>(own.a.begin(), own.a.begin() + 4), own.root_a,
                                 Metric::all());
  const auto code = [&](const ScoringClip* shared) -> std::optional<ErrorKind> {
    try {
      PairScorer scorer(a, b, paper_pairing(a, b), shared, nullptr);
    } catch (const Error& e) {
      return e.kind();
    }
    return std::nullopt;
  };
  EXPECT_EQ(code(&of_copy), ErrorKind::kInvalidArgument);
  EXPECT_EQ(code(&fewer_joints), ErrorKind::kInvalidArgument);
  EXPECT_THROW(ScoringClip(a, {own.a[0], 999}, own.root_a, Metric::all()), Error);
}

}  // namespace
}  // namespace motionsim
