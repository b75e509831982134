#include "motionsim/metrics/compare.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "metrics/synthetic_clip.h"
#include "motionsim/core/error.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim {
namespace {

std::vector<MetricScore> score_directly(const Motion& a, const Motion& b,
                                        const std::vector<Metric>& metrics) {
  PairScorer scorer(a, b, pair_joints(a.skeleton(), b.skeleton(), JointSelection{"paper"}));
  std::vector<MetricScore> out;
  for (const Metric& metric : metrics) out.push_back(scorer.score(metric));
  return out;
}

void expect_same_scores(const CompareResult& result, const std::vector<MetricScore>& expected) {
  ASSERT_EQ(result.scores.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(result.scores[i].score, expected[i].score) << result.metrics[i].name();
    EXPECT_EQ(result.scores[i].per_joint, expected[i].per_joint) << result.metrics[i].name();
  }
}

TEST(Compare, WarpModeNames) {
  for (WarpMode mode : {WarpMode::kUtw, WarpMode::kNone, WarpMode::kDtw}) {
    EXPECT_EQ(parse_warp_mode(warp_mode_name(mode)), mode);
  }
  EXPECT_EQ(warp_mode_name(WarpMode::kDtw), "dtw");
  EXPECT_FALSE(parse_warp_mode("DTW"));
  EXPECT_FALSE(parse_warp_mode(""));
}

TEST(Compare, SelectMetricsKeepsTableOneOrderOnce) {
  EXPECT_EQ(select_metrics({}).size(), 19u);
  const std::vector<std::string> names = {"pointcloud", "kendall-euler", "pearson-euler",
                                          "pointcloud"};
  const std::vector<Metric> metrics = select_metrics(names);
  ASSERT_EQ(metrics.size(), 3u);
  EXPECT_EQ(metrics[0].name(), "pearson-euler");
  EXPECT_EQ(metrics[1].name(), "kendall-euler");
  EXPECT_EQ(metrics[2].name(), "pointcloud");
  const std::vector<std::string> bad = {"angular", "cosine"};
  try {
    select_metrics(bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown metric 'cosine'"), std::string::npos) << what;
    EXPECT_NE(what.find("kendall-logmap"), std::string::npos) << what;
  }
}

TEST(Compare, EqualLengthsAreScoredAsTheyAre) {
  const Motion a = testing::walking_clip(50);
  const Motion b = testing::walking_clip(50, 0.4);
  const std::vector<Metric> all(Metric::all().begin(), Metric::all().end());
  for (WarpMode mode : {WarpMode::kUtw, WarpMode::kNone}) {
    CompareOptions options;
    options.warp = mode;
    const CompareResult result = compare_motions(a, b, options);
    EXPECT_EQ(result.frames, 50);
    EXPECT_EQ(result.joints.size(), 8);
    EXPECT_EQ(result.metrics, all);
    expect_same_scores(result, score_directly(a, b, all));
  }
}

TEST(Compare, UnequalLengthsAreResampledOntoTheSecondClip) {
  const Motion a = testing::walking_clip(41);
  const Motion b = testing::walking_clip(60, 0.2);
  const std::vector<Metric> metrics =
      select_metrics(std::vector<std::string>{"kendall-euler", "angular"});
  for (UtwMode utw : {UtwMode::kSlerp, UtwMode::kEuler}) {
    CompareOptions options;
    options.metrics = metrics;
    options.utw = utw;
    const CompareResult result = compare_motions(a, b, options);
    EXPECT_EQ(result.frames, 60);
    expect_same_scores(result, score_directly(resample_uniform(a, 60, utw), b, metrics));
  }
}

TEST(Compare, DtwAlignsTheFirstClipOntoTheSecond) {
  const Motion a = testing::walking_clip(45);
  const Motion b = testing::walking_clip(52, 0.3);
  CompareOptions options;
  options.warp = WarpMode::kDtw;
  const CompareResult result = compare_motions(a, b, options);
  const JointPairing joints = pair_joints(a.skeleton(), b.skeleton(), JointSelection{"paper"});
  const Motion aligned = apply_time_warp(a, dynamic_time_warp(a, b, joints), b.fps());
  const std::vector<Metric> all(Metric::all().begin(), Metric::all().end());
  expect_same_scores(result, score_directly(aligned, b, all));
  // A clip aligned onto itself is scored as identical.
  const CompareResult self = compare_motions(b, b, options);
  for (std::size_t i = 0; i < self.metrics.size(); ++i) {
    if (self.metrics[i].is_distance()) {
      EXPECT_EQ(self.scores[i].score, 0.0) << self.metrics[i].name();
    }
  }
}

TEST(Compare, DtwUsesTheOptionsBand) {
  const Motion a = testing::walking_clip(45);
  const Motion b = testing::walking_clip(60, 0.9);
  CompareOptions options;
  options.warp = WarpMode::kDtw;
  options.dtw.band = 0.05;
  const CompareResult result = compare_motions(a, b, options);
  const JointPairing joints = pair_joints(a.skeleton(), b.skeleton(), JointSelection{"paper"});
  DtwOptions banded;
  banded.band = 0.05;
  const DtwResult warp = dynamic_time_warp(a, b, joints, banded);
  EXPECT_GT(warp.band_half_width, 0);
  const Motion aligned = apply_time_warp(a, warp, b.fps());
  const std::vector<Metric> all(Metric::all().begin(), Metric::all().end());
  expect_same_scores(result, score_directly(aligned, b, all));
  // A band this narrow forces another path than the unconstrained one.
  EXPECT_NE(dynamic_time_warp(a, b, joints).path, warp.path);
}

TEST(Compare, NoWarpRefusesDifferentLengthsNamingBothClips) {
  const Motion a = testing::walking_clip(30);
  const Motion b = testing::walking_clip(31);
  CompareOptions options;
  options.warp = WarpMode::kNone;
  try {
    compare_motions(a, b, options, "a.bvh", "b.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    const std::string what = e.what();
    EXPECT_NE(what.find("different lengths (a.bvh: 30 frames, b.bvh: 31 frames)"),
              std::string::npos)
        << what;
  }
}

TEST(Compare, EachClipUsesItsOwnJointMap) {
  // b's rig calls the right knee "Q17", a name that says nothing (and a
  // clip built in memory carries no posed frames for the topology rule):
  // only b's map knows it.
  const Motion a = testing::walking_clip(20);
  std::vector<JointDesc> descs = a.skeleton().descs();
  for (JointDesc& desc : descs) {
    if (desc.name == "RightLeg") desc.name = "Q17";
  }
  Motion b(std::make_shared<const Skeleton>(std::move(descs)), a.fps(), a.frame_count(),
           a.has_euler());
  for (int f = 0; f < a.frame_count(); ++f) {
    for (int j = 0; j < a.joint_count(); ++j) {
      b.rotation(f, j) = a.rotation(f, j);
      b.translation(f, j) = a.translation(f, j);
      b.euler(f, j) = a.euler(f, j);
    }
  }
  CompareOptions options;
  options.metrics = select_metrics(std::vector<std::string>{"angular"});
  EXPECT_THROW(compare_motions(a, b, options, "a", "b"), Error);
  options.joint_map_b = {{"rknee", "Q17"}};
  const CompareResult result = compare_motions(a, b, options, "a", "b");
  EXPECT_EQ(result.scores[0].score, 0.0);  // the same motion under another name
  EXPECT_EQ(b.skeleton().name(result.joints.b[7]), "Q17");
}

}  // namespace
}  // namespace motionsim
