#include "motionsim/metrics/pair_scorer.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"

namespace motionsim {
namespace {

using Eigen::AngleAxisd;
using Eigen::Vector3d;

JointPairing paper_pairing(const Motion& a, const Motion& b) {
  return pair_joints(a.skeleton(), b.skeleton(), JointSelection{"paper"});
}

MetricScore score(const Motion& a, const Motion& b, const Metric& metric) {
  PairScorer scorer(a, b, paper_pairing(a, b));
  return scorer.score(metric);
}

std::optional<ErrorKind> construction_error(const Motion& a, const Motion& b, JointPairing joints) {
  try {
    PairScorer scorer(a, b, std::move(joints));
  } catch (const Error& e) {
    return e.kind();
  }
  return std::nullopt;
}

TEST(PairScorer, SelfComparisonIsPerfectForAllNineteen) {
  const Motion clip = testing::walking_clip(60);
  PairScorer scorer(clip, clip, paper_pairing(clip, clip));
  EXPECT_EQ(scorer.frame_count(), 60);
  for (const Metric& metric : Metric::all()) {
    const MetricScore s = scorer.score(metric);
    ASSERT_EQ(s.per_joint.size(), 8u) << metric.name();
    // Identity: a series correlates perfectly with itself; a clip is at
    // distance 0 from itself (the point cloud fit of identical clouds is
    // exactly the identity).
    // Distances are exactly 0. Correlations are 1 to rounding: Spearman's
    // Pearson-of-ranks can land one ulp below 1 (0.9999999999999999).
    if (metric.is_distance()) {
      EXPECT_EQ(s.score, 0.0) << metric.name();
      for (double value : s.per_joint) EXPECT_EQ(value, 0.0) << metric.name();
    } else {
      EXPECT_NEAR(s.score, 1.0, 1e-14) << metric.name();
      for (double value : s.per_joint) EXPECT_NEAR(value, 1.0, 1e-14) << metric.name();
    }
  }
}

TEST(PairScorer, ScoreIsTheMeanOfThePerJointValues) {
  // Joints weigh equally: score = total / (joints x terms), per joint =
  // joint total / terms, so the score is the mean of the per-joint values.
  const Motion a = testing::walking_clip(50, 0.0);
  const Motion b = testing::walking_clip(50, 1.3);
  PairScorer scorer(a, b, paper_pairing(a, b));
  for (const Metric& metric : Metric::all()) {
    const MetricScore s = scorer.score(metric);
    const double mean =
        std::accumulate(s.per_joint.begin(), s.per_joint.end(), 0.0) / s.per_joint.size();
    EXPECT_NEAR(s.score, mean, 1e-12) << metric.name();
    if (metric.is_distance()) {
      EXPECT_GT(s.score, 0.0) << metric.name();
    } else {
      EXPECT_LT(s.score, 1.0) << metric.name();
    }
  }
}

TEST(PairScorer, AngularDistanceOfAQuarterTurnOnOneJoint) {
  // Left elbow turned a further 90 deg about X at every frame: that joint is
  // (2/pi) acos(cos 45 deg) = 0.5 away at each frame, the other 7 are 0.
  const Motion a = testing::walking_clip(20);
  Motion b = a.clone();
  const int elbow = *a.skeleton().find("LeftForeArm");
  const Eigen::Quaterniond quarter(AngleAxisd(std::numbers::pi / 2, Vector3d::UnitX()));
  for (int f = 0; f < b.frame_count(); ++f) b.rotation(f, elbow) = b.rotation(f, elbow) * quarter;
  const MetricScore s = score(a, b, Metric::distance(DistanceKind::kAngular));
  const JointPairing pairing = paper_pairing(a, b);
  for (int i = 0; i < pairing.size(); ++i) {
    EXPECT_NEAR(s.per_joint[i], pairing.a[i] == elbow ? 0.5 : 0.0, 1e-12) << pairing.names[i];
  }
  EXPECT_NEAR(s.score, 0.5 / 8, 1e-12);
}

TEST(PairScorer, PositionDistanceOfATwoJointClipWithAKnownOffset) {
  // Root plus one child. The child's offset differs by (0, 0, 3) between the
  // clips, so its root-relative position t(H^-1 G) = offset differs by 3 at
  // every frame whatever the root does.
  const auto rig = [](double z) {
    JointDesc root, child;
    root.name = "root";
    child.name = "child";
    child.parent = 0;
    child.rest_offset = Vector3d(10, 0, z);
    return std::make_shared<const Skeleton>(std::vector<JointDesc>{root, child}, "two-joint");
  };
  Motion a(rig(0.0), 30.0, 5, false), b(rig(3.0), 30.0, 5, false);
  for (int f = 0; f < 5; ++f) {
    const Eigen::Quaterniond turn(AngleAxisd(0.3 * f, Vector3d(1, 1, 0).normalized()));
    for (Motion* m : {&a, &b}) {
      m->rotation(f, 0) = turn;
      m->translation(f, 0) = Vector3d(f, 2.0 * f, 0);
      m->rotation(f, 1) = Eigen::Quaterniond(AngleAxisd(0.2 * f, Vector3d::UnitZ()));
    }
  }
  JointPairing pairing;
  pairing.names = {"child"};
  pairing.a = {1};
  pairing.b = {1};
  PairScorer scorer(a, b, pairing);
  const MetricScore position = scorer.score(Metric::distance(DistanceKind::kPosition));
  EXPECT_NEAR(position.score, 3.0, 1e-12);
  EXPECT_NEAR(position.per_joint[0], 3.0, 1e-12);
  // The offset is constant, so the velocities agree: 0.
  EXPECT_NEAR(scorer.score(Metric::distance(DistanceKind::kVelocity)).score, 0.0, 1e-12);
  // Same local rotations: angular distance 0.
  EXPECT_EQ(scorer.score(Metric::distance(DistanceKind::kAngular)).score, 0.0);
}

TEST(PairScorer, VelocityIgnoresAConstantRootOffset) {
  // Root translated by a constant: root-relative positions, hence their
  // frame-to-frame changes, are unchanged.
  const Motion a = testing::walking_clip(40);
  const Motion b = testing::moved_clip(a, Eigen::Isometry3d(Eigen::Translation3d(25, 3, -60)));
  EXPECT_NEAR(score(a, b, Metric::distance(DistanceKind::kVelocity)).score, 0.0, 1e-9);
  EXPECT_NEAR(score(a, b, Metric::distance(DistanceKind::kPosition)).score, 0.0, 1e-9);
}

TEST(PairScorer, PointCloudRemovesATurnAboutYAndAGroundShift) {
  // The whole clip turned 0.9 rad about the vertical and shifted in X/Z (on
  // the root): the Kovar-Gleicher fit undoes it, and root-relative positions
  // never saw it.
  const Motion a = testing::walking_clip(40);
  const Motion b = testing::moved_clip(
      a, Eigen::Isometry3d(Eigen::Translation3d(-35, 0, 80) * AngleAxisd(0.9, Vector3d::UnitY())));
  EXPECT_NEAR(score(a, b, Metric::distance(DistanceKind::kPointCloud)).score, 0.0, 1e-9);
  EXPECT_NEAR(score(a, b, Metric::distance(DistanceKind::kPosition)).score, 0.0, 1e-9);
}

TEST(PairScorer, PointCloudKeepsATiltAboutX) {
  // A turn about X is not a ground-plane move: the point cloud sees it, the
  // root-relative position metric does not.
  const Motion a = testing::walking_clip(40);
  const Motion b = testing::moved_clip(a, Eigen::Isometry3d(AngleAxisd(0.5, Vector3d::UnitX())));
  EXPECT_GT(score(a, b, Metric::distance(DistanceKind::kPointCloud)).score, 1.0);
  EXPECT_NEAR(score(a, b, Metric::distance(DistanceKind::kPosition)).score, 0.0, 1e-9);
}

TEST(PairScorer, RefusesUnequalLengthsAndEmptyPairings) {
  const Motion a = testing::walking_clip(30);
  const Motion b = testing::walking_clip(31);
  EXPECT_EQ(construction_error(a, b, paper_pairing(a, b)), ErrorKind::kIncompatible);
  EXPECT_EQ(construction_error(a, a, JointPairing{}), ErrorKind::kIncompatible);
  JointPairing out_of_range = paper_pairing(a, a);
  out_of_range.b[0] = 99;
  EXPECT_EQ(construction_error(a, a, out_of_range), ErrorKind::kIncompatible);
  EXPECT_EQ(construction_error(a, a, paper_pairing(a, a)), std::nullopt);
}

TEST(PairScorer, VelocityNeedsTwoFrames) {
  const Motion one = testing::walking_clip(1);
  PairScorer scorer(one, one, paper_pairing(one, one));
  EXPECT_EQ(scorer.score(Metric::distance(DistanceKind::kPosition)).score, 0.0);
  EXPECT_THROW(scorer.score(Metric::distance(DistanceKind::kVelocity)), Error);
}

// One side of a pair as a search clip holds it: the paired joints' rotations
// (w, x, y, z) and Euler values in flat arrays, read by a track of arrays.
struct ArraySide {
  std::vector<double> rotations;
  std::vector<double> euler;
  PoseTrack track() const {
    const auto joints = static_cast<int>(euler.size() / 3 / frames);
    return PoseTrack::of_arrays(120.0, frames, joints, rotations, euler);
  }
  int frames = 0;
};

ArraySide array_side(const Motion& motion, const std::vector<int>& joints) {
  ArraySide side;
  side.frames = motion.frame_count();
  for (int f = 0; f < motion.frame_count(); ++f) {
    for (int j : joints) {
      const Eigen::Quaterniond& q = motion.rotation(f, j);
      side.rotations.insert(side.rotations.end(), {q.w(), q.x(), q.y(), q.z()});
      const Vector3d& e = motion.euler(f, j).xyz_deg;
      side.euler.insert(side.euler.end(), {e.x(), e.y(), e.z()});
    }
  }
  return side;
}

TEST(PairScorer, TracksOfArraysScoreAsTheMotionsBitForBit) {
  // The rerank's path (a search clip and the query, neither a Motion) against
  // compare's (the Motions), every rotation-based metric, with and without a
  // ScoringClip of the query side.
  const Motion a = testing::walking_clip(50, 0.0);
  const Motion b = testing::walking_clip(50, 1.3);
  const JointPairing pairing = paper_pairing(a, b);
  const ArraySide side_a = array_side(a, pairing.a), side_b = array_side(b, pairing.b);
  PairScorer motions(a, b, pairing);
  PairScorer tracks(side_a.track(), side_b.track());
  std::vector<Metric> rotation_based;
  for (const Metric& metric : Metric::all()) {
    if (metric.is_correlation() || metric.distance_kind() == DistanceKind::kAngular)
      rotation_based.push_back(metric);
  }
  ASSERT_EQ(rotation_based.size(), 16u);
  const ScoringClip shared_b(side_b.track(), rotation_based);
  PairScorer with_shared(side_a.track(), side_b.track(), nullptr, &shared_b);
  for (const Metric& metric : rotation_based) {
    const MetricScore expected = motions.score(metric);
    for (PairScorer* scorer : {&tracks, &with_shared}) {
      const MetricScore got = scorer->score(metric);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(got.score),
                std::bit_cast<std::uint64_t>(expected.score))
          << metric.name();
      EXPECT_EQ(got.per_joint, expected.per_joint) << metric.name();
    }
  }
}

TEST(PairScorer, TracksWithoutARigRefuseThePositionDistances) {
  const Motion a = testing::walking_clip(20);
  const JointPairing pairing = paper_pairing(a, a);
  const ArraySide side = array_side(a, pairing.a);
  PairScorer scorer(side.track(), PoseTrack(a, pairing.a, pairing.root_a));
  for (DistanceKind kind :
       {DistanceKind::kPosition, DistanceKind::kVelocity, DistanceKind::kPointCloud}) {
    try {
      scorer.score(Metric::distance(kind));
      ADD_FAILURE() << Metric::distance(kind).name() << " scored a track without positions";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
      EXPECT_NE(std::string(e.what()).find(Metric::distance(kind).name()), std::string::npos)
          << e.what();
    }
    const Metric metric = Metric::distance(kind);
    EXPECT_THROW(ScoringClip(side.track(), {&metric, 1}), Error);
  }
  EXPECT_EQ(scorer.score(Metric::distance(DistanceKind::kAngular)).score, 0.0);
}

TEST(PairScorer, RefusesTracksOfUnequalLengthsOrJoints) {
  const Motion a = testing::walking_clip(30);
  const Motion b = testing::walking_clip(31);
  const auto error = [](const PoseTrack& x, const PoseTrack& y) -> std::optional<ErrorKind> {
    try {
      PairScorer scorer(x, y);
    } catch (const Error& e) {
      return e.kind();
    }
    return std::nullopt;
  };
  EXPECT_EQ(error(PoseTrack(a, {1, 2}, 0), PoseTrack(b, {1, 2}, 0)), ErrorKind::kIncompatible);
  EXPECT_EQ(error(PoseTrack(a, {1, 2}, 0), PoseTrack(a, {1}, 0)), ErrorKind::kIncompatible);
  EXPECT_EQ(error(PoseTrack(a, {}, 0), PoseTrack(a, {}, 0)), ErrorKind::kIncompatible);
  EXPECT_EQ(error(PoseTrack(a, {1, 2}, 0), PoseTrack(a, {3, 4}, 0)), std::nullopt);
}

}  // namespace
}  // namespace motionsim
