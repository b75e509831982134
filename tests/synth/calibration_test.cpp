// Acceptance of the calibrated default data set (issue 15, docs/synth.md):
// `motionsim synth` with its defaults, then the evaluation, compared with
// the same evaluation of the 48 real BCU takes. Both Table 1s are computed
// here, nothing is hard-coded; the real data set is required under CI and
// the test is skipped without it elsewhere. A CTest label of its own
// (`ctest -L calibration`), as it evaluates the 48 real takes (~10 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "motionsim/correlation/correlation.h"
#include "motionsim/eval/claims.h"
#include "motionsim/eval/evaluation.h"
#include "motionsim/eval/variation.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

using testing::TempDir;

// Table values do not depend on the bootstrap; the claims' verdicts need it
// (`motionsim evaluate`'s default of 1000 resamples for the default set).
EvaluationResult evaluate_folder(const std::vector<std::string>& paths, int bootstrap) {
  EvaluationOptions options;
  options.bootstrap = bootstrap;
  options.measure_timing = false;
  return evaluate_takes(group_takes(collect_take_files(paths)), options);
}

struct Table {
  std::vector<std::string> names;
  std::map<std::string, std::array<double, 4>>
      cells;  // alignment overlap, MAP, similarity overlap, MAP
};

Table table_of(const EvaluationResult& result) {
  Table table;
  for (const MetricResult& m : result.metrics) {
    const ComparisonResult& a = m.of(Comparison::kAlignment);
    const ComparisonResult& s = m.of(Comparison::kSimilarity);
    table.names.push_back(m.metric.name());
    table.cells[m.metric.name()] = {a.overlap.value, a.map.value, s.overlap.value, s.map.value};
  }
  return table;
}

double column_spearman(const Table& x, const Table& y, int column) {
  std::vector<double> a, b;
  for (const std::string& name : x.names) {
    a.push_back(x.cells.at(name)[column]);
    b.push_back(y.cells.at(name)[column]);
  }
  CorrelationWorkspace workspace;
  return spearman(a, b, workspace);
}

// Metric names sorted from best to worst in a column (overlap: lower is
// better; MAP: higher is better).
std::vector<std::string> ranking(const Table& t, int column) {
  std::vector<std::string> names = t.names;
  const bool lower_better = column % 2 == 0;
  std::stable_sort(names.begin(), names.end(), [&](const std::string& p, const std::string& q) {
    return lower_better ? t.cells.at(p)[column] < t.cells.at(q)[column]
                        : t.cells.at(p)[column] > t.cells.at(q)[column];
  });
  return names;
}

void print_tables(const Table& synth, const Table& real) {
  std::cout << std::fixed << std::setprecision(3)
            << "metric                  align overlap   align MAP     sim overlap     sim MAP\n"
            << "                        synth  real    synth  real   synth  real     synth  real\n";
  for (const std::string& name : synth.names) {
    std::cout << std::left << std::setw(22) << name << std::right;
    for (int c = 0; c < 4; ++c)
      std::cout << "  " << synth.cells.at(name)[c] << ' ' << real.cells.at(name)[c];
    std::cout << '\n';
  }
}

const char* const kParams[] = {"euler", "quaternion", "matrix", "displacement", "logmap"};

class Calibration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (testing::bcu_fbx_dir().empty()) return;
    TempDir dir;
    write_synthetic_dataset(SynthOptions{}, dir.path().string());
    const EvaluationResult synth =
        evaluate_folder({dir.path().string()}, EvaluationOptions{}.bootstrap);
    synth_ = new Table(table_of(synth));
    for (const ClaimResult& claim : test_claims(synth)) {
      claims_[claim.claim.key] = claim.verdict;
      std::cout << "claim on the default set: " << claim.claim.key << ": "
                << verdict_name(claim.verdict) << " (" << claim.holds << " hold, "
                << claim.not_separated << " not separated, " << claim.reversed << " reversed)\n";
      for (const ComparisonTest& c : claim.comparisons) {
        if (claim.claim.key == "rank-beats-pearson-means" ||
            claim.claim.key == "kendall-best-correlation" ||
            claim.claim.key == "correlation-beats-distance") {
          std::cout << "    " << c.comparison.a.key << " vs " << c.comparison.b.key << ": "
                    << verdict_name(c.verdict) << '\n';
        }
      }
    }
    real_ = new Table(table_of(evaluate_folder({testing::bcu_fbx_dir().string()}, 0)));
    print_tables(*synth_, *real_);
    for (int c = 0; c < 4; ++c) {
      static const char* const kColumns[] = {"alignment overlap", "alignment MAP",
                                             "similarity overlap", "similarity MAP"};
      std::cout << "Spearman over the 19 metrics, " << kColumns[c] << ": "
                << column_spearman(*synth_, *real_, c) << '\n';
    }
  }
  static void TearDownTestSuite() {
    delete synth_;
    delete real_;
    synth_ = real_ = nullptr;
  }
  static Table* synth_;
  static Table* real_;
  static std::map<std::string, Verdict> claims_;  // the default set's claim verdicts
};
Table* Calibration::synth_ = nullptr;
Table* Calibration::real_ = nullptr;
std::map<std::string, Verdict> Calibration::claims_;

TEST_F(Calibration, AlignmentColumnsRankTheMetricsLikeTheRealTakes) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  EXPECT_GE(column_spearman(*synth_, *real_, 0), 0.8) << "alignment overlap";
  EXPECT_GE(column_spearman(*synth_, *real_, 1), 0.8) << "alignment MAP";
}

TEST_F(Calibration, VelocityIsTheWorstSimilarityMetricOnBoth) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  for (const Table* t : {synth_, real_}) {
    EXPECT_EQ(ranking(*t, 2).back(), "velocity")
        << (t == synth_ ? "synthetic" : "real") << " similarity overlap";
    EXPECT_EQ(ranking(*t, 3).back(), "velocity")
        << (t == synth_ ? "synthetic" : "real") << " similarity MAP";
  }
}

TEST_F(Calibration, CorrelationBeatsDistanceForAlignmentOnTheDefaultSet) {
  // The paper's finding (section 5): the best correlation metric separates
  // Aligned from Non-aligned better than the best distance.
  MOTIONSIM_REQUIRE_BCU_DATA();
  for (const int column : {0, 1}) {
    const std::vector<std::string> order = ranking(*synth_, column);
    const Metric best = *Metric::parse(order.front());
    EXPECT_TRUE(best.is_correlation())
        << "best alignment metric (column " << column << "): " << order.front();
  }
}

TEST_F(Calibration, KendallBeatsPearsonForAlignmentOnTheDefaultSet) {
  // The paper's finding that rank correlations beat Pearson for alignment,
  // in the form the default set shows it: Kendall (the best rank
  // correlation) has the lower overlap and the higher MAP than Pearson on
  // average over the five parameterisations. (Not in every one: on the
  // default set Pearson wins matrix overlap and displacement MAP narrowly,
  // and Spearman is level with Pearson; see docs/synth.md.)
  MOTIONSIM_REQUIRE_BCU_DATA();
  for (const Table* t : {synth_, real_}) {
    double kendall_overlap = 0, pearson_overlap = 0, kendall_map = 0, pearson_map = 0;
    for (const char* p : kParams) {
      const std::string param(p);
      kendall_overlap += t->cells.at("kendall-" + param)[0];
      pearson_overlap += t->cells.at("pearson-" + param)[0];
      kendall_map += t->cells.at("kendall-" + param)[1];
      pearson_map += t->cells.at("pearson-" + param)[1];
    }
    const char* which = t == synth_ ? "synthetic" : "real";
    EXPECT_LT(kendall_overlap, pearson_overlap) << which;
    EXPECT_GT(kendall_map, pearson_map) << which;
  }
}

TEST_F(Calibration, TheDefaultSetsClaimsShowThePapersAlignmentFindings) {
  // The claims of eval/claims.h (paired bootstrap over the 8 movements, as
  // `motionsim evaluate` prints them for the demo): "correlation beats
  // distance for alignment" holds; the rank-correlation claims are not
  // reversed (with 8 movements the Kendall-Pearson differences, +0.015 in
  // overlap and MAP, are not separated from 0); velocity is separated as the
  // worst similarity metric.
  MOTIONSIM_REQUIRE_BCU_DATA();
  EXPECT_EQ(claims_.at("correlation-beats-distance"), Verdict::kHolds);
  EXPECT_EQ(claims_.at("velocity-worst-similarity"), Verdict::kHolds);
  for (const char* key :
       {"rank-beats-pearson", "rank-beats-pearson-means", "kendall-best-correlation",
        "displacement-kendall-best", "velocity-worst-alignment"}) {
    EXPECT_NE(claims_.at(key), Verdict::kReversed) << key;
  }
}

// The distances beat the correlations for similarity (issue 15; docs/synth.md,
// "Similarity"): on the real takes because of one movement whose takes do not
// correlate unless aligned (3_Jumps) and related movements that share a
// timing shape in another posture (Highchair_Movement, Low_Chair_Movements);
// the default set has both (ThreeJumps, Wave and WaveLow).
TEST_F(Calibration, AngularAndPositionAreTheTwoBestSimilarityMetricsOnBoth) {
  MOTIONSIM_REQUIRE_BCU_DATA();
  for (const Table* t : {synth_, real_}) {
    const std::vector<std::string> order = ranking(*t, 2);
    const std::vector<std::string> best_two(order.begin(), order.begin() + 2);
    EXPECT_TRUE((best_two == std::vector<std::string>{"angular", "position"} ||
                 best_two == std::vector<std::string>{"position", "angular"}))
        << (t == synth_ ? "synthetic" : "real") << " similarity overlap: best two " << best_two[0]
        << ", " << best_two[1];
  }
}

}  // namespace
}  // namespace motionsim
