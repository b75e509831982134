// The claims tables (report/claims_table.h) on a hand-built evaluation.
#include "motionsim/report/claims_table.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "motionsim/eval/pair_sets.h"
#include "motionsim/report/table1.h"

namespace motionsim {
namespace {

const Metric kKendall =
    Metric::correlation(CorrelationMethod::kKendall, Parameterisation::kDisplacement);
const Metric kVelocity = Metric::distance(DistanceKind::kVelocity);

// Two movements; kendall-displacement separates Aligned (1.0) from
// Non-aligned (0.0) perfectly, velocity gives every pair the same distance.
EvaluationResult hand_built(int replicates) {
  EvaluationResult result;
  result.sets = build_pair_sets(2);
  result.movements.resize(2);
  result.bootstrap = replicates;
  result.seed = 9;
  std::vector<double> separating(result.sets.pairs.size(), 0.5),
      constant(result.sets.pairs.size(), 1.0);
  for (int member : result.sets.of(PairSet::kAligned)) separating[member] = 1.0;
  for (int member : result.sets.of(PairSet::kNonAligned)) separating[member] = 0.0;
  const auto counts = draw_movement_counts(2, replicates, 9);
  result.metrics.push_back(test_metric(kKendall, result.sets, separating, {}, counts));
  result.metrics.push_back(test_metric(kVelocity, result.sets, constant, {}, counts));
  return result;
}

TEST(ClaimsTable, MarkdownRowsOfTheTestableClaims) {
  const EvaluationResult result = hand_built(200);
  const std::string md = claims_markdown(result);
  // Only these two metrics: "displacement+Kendall is best" and "velocity is
  // the worst" (alignment, similarity) each keep their one comparison.
  EXPECT_NE(
      md.find("Claims tested (UTW slerp; paired bootstrap over movements, 200 resamples, seed 9)"),
      std::string::npos);
  EXPECT_NE(md.find("| **1. Displacement vector + Kendall is the best alignment metric** |"),
            std::string::npos);
  EXPECT_NE(md.find("| **2. Positional velocity is the worst alignment metric** |"),
            std::string::npos);
  EXPECT_NE(md.find("| **3. Positional velocity is the worst similarity metric** |"),
            std::string::npos);
  EXPECT_EQ(md.find("| **4."), std::string::npos);
  // Perfect separation (overlap 0, MAP 1) against complete overlap (0.5 and
  // the MAP of one tied block): +0.500 in overlap in every resample.
  const double map_b = result.metrics[1].of(Comparison::kAlignment).map.value;
  char map_diff[32];
  std::snprintf(map_diff, sizeof map_diff, "%+.3f", 1.0 - map_b);
  EXPECT_NE(
      md.find("| Displacement vector Kendall vs Positional velocity | +0.500 [+0.500, +0.500] | " +
              std::string(map_diff)),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| holds |"), std::string::npos);
}

TEST(ClaimsTable, WithoutBootstrapNoVerdict) {
  const EvaluationResult result = hand_built(0);
  const std::string md = claims_markdown(result);
  EXPECT_NE(md.find("off (0 resamples)"), std::string::npos);
  EXPECT_NE(md.find("| +0.500 | "), std::string::npos);  // the difference, without interval
  EXPECT_NE(md.find("**untested**"), std::string::npos);
  EXPECT_EQ(md.find("holds |"), std::string::npos);
}

TEST(ClaimsTable, JsonAndSummary) {
  const EvaluationResult result = hand_built(100);
  const nlohmann::json json = nlohmann::json::parse(evaluation_json(result));
  ASSERT_EQ(json["claims"].size(), 3u);
  const nlohmann::json& c = json["claims"][0];
  EXPECT_EQ(c["key"], "displacement-kendall-best");
  EXPECT_EQ(c["task"], "alignment");
  EXPECT_EQ(c["verdict"], "holds");
  EXPECT_EQ(c["comparisons"][0]["a"]["label"], "Displacement vector Kendall");
  EXPECT_EQ(c["comparisons"][0]["b"]["metrics"], nlohmann::json({"velocity"}));
  EXPECT_DOUBLE_EQ(c["comparisons"][0]["overlap_diff"]["value"].get<double>(), 0.5);
  EXPECT_EQ(c["comparisons"][0]["overlap_diff"]["verdict"], "holds");

  EvaluationResult euler = hand_built(100);
  euler.utw = UtwMode::kEuler;
  const std::vector<EvaluationResult> runs = {result, euler};
  const std::string summary = claims_summary_markdown(runs);
  EXPECT_NE(summary.find("| Claim | Task | UTW slerp | UTW euler |"), std::string::npos);
  EXPECT_NE(summary.find("| 1. Displacement vector + Kendall is the best alignment metric | "
                         "alignment | holds (1/1 hold, "
                         "0 reversed) | holds (1/1 hold, 0 reversed) |"),
            std::string::npos)
      << summary;
}

}  // namespace
}  // namespace motionsim
