// motionsim compare: self-comparison through the CLI, the JSON layout, warp
// modes and the usage errors.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "bad_input_support.h"
#include "motionsim/metrics/metric.h"
#include "support/test_data.h"

namespace motionsim::testing {
namespace {

using cli::paper_rig_bvh;
using cli::quote;

nlohmann::json parse_json(const CliResult& result) {
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out);
}

// Self-comparison: 1 for every correlation, 0 for every distance, for the
// score and for every joint.
void expect_perfect_self_scores(const nlohmann::json& json) {
  ASSERT_EQ(json["scores"].size(), 19u);
  for (const Metric& metric : Metric::all()) {
    const std::string name = metric.name();
    // Distances exactly 0; correlations 1 to rounding (Spearman's
    // Pearson-of-ranks can land one ulp below 1).
    const double expected = metric.is_correlation() ? 1.0 : 0.0;
    const double tolerance = metric.is_correlation() ? 1e-14 : 0.0;
    EXPECT_NEAR(json["scores"][name].get<double>(), expected, tolerance) << name;
    for (const auto& [joint, value] : json["per_joint"][name].items()) {
      EXPECT_NEAR(value.get<double>(), expected, tolerance) << name << " " << joint;
    }
  }
}

TEST(CompareCommand, SelfComparisonOfABvhIsPerfectForAllNineteen) {
  TempDir dir;
  const std::string clip = dir.file("clip.bvh");
  write_text_file(clip, paper_rig_bvh(40));
  const nlohmann::json json =
      parse_json(run_cli("compare " + quote(clip) + " " + quote(clip) + " --json"));
  EXPECT_EQ(json["a"], clip);
  EXPECT_EQ(json["b"], clip);
  EXPECT_EQ(json["frames"], 40);
  EXPECT_EQ(json["warp"], "utw");
  EXPECT_EQ(json["utw"], "slerp");
  // The paper's eight joints, in its order.
  const nlohmann::json joints = {"lshoulder", "lelbow", "lhip", "lknee",
                                 "rshoulder", "relbow", "rhip", "rknee"};
  EXPECT_EQ(json["joints"], joints);
  expect_perfect_self_scores(json);
}

TEST(CompareCommand, SelfComparisonOfAnFbxTakeIsPerfect) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  const std::string take = (bcu_fbx_dir() / "Walk_01.fbx").string();
  expect_perfect_self_scores(
      parse_json(run_cli("compare " + quote(take) + " " + quote(take) + " --json")));
}

TEST(CompareCommand, ChosenMetricsOnlyAndAReadableTable) {
  TempDir dir;
  const std::string a = dir.file("a.bvh"), b = dir.file("b.bvh");
  write_text_file(a, paper_rig_bvh(30));
  write_text_file(b, paper_rig_bvh(30, "LeftForeArm", 0.5));
  const nlohmann::json json =
      parse_json(run_cli("compare " + quote(a) + " " + quote(b) +
                         " --metric angular --metric kendall-displacement --json"));
  ASSERT_EQ(json["scores"].size(), 2u);
  // Different clips: a positive distance and a correlation below 1.
  EXPECT_GT(json["scores"]["angular"].get<double>(), 0.0);
  EXPECT_LT(json["scores"]["kendall-displacement"].get<double>(), 1.0);
  EXPECT_EQ(json["per_joint"]["angular"].size(), 8u);

  const CliResult table = run_cli("compare " + quote(a) + " " + quote(b) + " --metric position");
  EXPECT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("position"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("lshoulder"), std::string::npos) << table.out;
}

TEST(CompareCommand, UnequalLengthsAreResampledByDefault) {
  TempDir dir;
  const std::string a = dir.file("a.bvh"), b = dir.file("b.bvh");
  write_text_file(a, paper_rig_bvh(45));
  write_text_file(b, paper_rig_bvh(30));
  // UTW resamples A onto B's 30 frames.
  const nlohmann::json utw =
      parse_json(run_cli("compare " + quote(a) + " " + quote(b) + " --json --metric angular"));
  EXPECT_EQ(utw["frames"], 30);
  const nlohmann::json dtw = parse_json(
      run_cli("compare " + quote(a) + " " + quote(b) + " --warp dtw --json --metric angular"));
  EXPECT_EQ(dtw["frames"], 30);
  EXPECT_EQ(dtw["warp"], "dtw");
}

TEST(CompareCommand, UnequalLengthsWithoutWarpingAreIncompatible) {
  TempDir dir;
  const std::string a = dir.file("a.bvh"), b = dir.file("b.bvh");
  write_text_file(a, paper_rig_bvh(31));
  write_text_file(b, paper_rig_bvh(30));
  const CliResult result = run_cli("compare " + quote(a) + " " + quote(b) + " --warp none");
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_NE(result.err.find("different lengths"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
}

TEST(CompareCommand, UnknownMetricIsAUsageErrorListingTheValidNames) {
  TempDir dir;
  const std::string clip = dir.file("clip.bvh");
  write_text_file(clip, paper_rig_bvh(10));
  const CliResult result =
      run_cli("compare " + quote(clip) + " " + quote(clip) + " --metric cosine");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("cosine"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("kendall-logmap"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("pointcloud"), std::string::npos) << result.err;
}

TEST(CompareCommand, UnknownWarpIsAUsageError) {
  TempDir dir;
  const std::string clip = dir.file("clip.bvh");
  write_text_file(clip, paper_rig_bvh(10));
  EXPECT_EQ(run_cli("compare " + quote(clip) + " " + quote(clip) + " --warp fast").exit_code, 1);
}

TEST(BenchCommand, JsonHasOneTimePerMetric) {
  // Structure only: the numbers are timings and are not checked.
  TempDir dir;
  const std::string clip = dir.file("clip.bvh");
  write_text_file(clip, paper_rig_bvh(20));
  const nlohmann::json json =
      parse_json(run_cli("bench " + quote(clip) + " " + quote(clip) + " --json --repeat 1"));
  ASSERT_EQ(json.size(), 19u);
  for (const Metric& metric : Metric::all())
    EXPECT_TRUE(json[metric.name()].is_number()) << metric.name();
  EXPECT_EQ(run_cli("bench " + quote(clip) + " " + quote(clip) + " --repeat 0").exit_code, 1);
}

}  // namespace
}  // namespace motionsim::testing
