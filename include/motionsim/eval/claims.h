#pragma once
// The paper's conclusions as comparisons between metrics, tested with a
// paired bootstrap over movements.
//
// A claim ("Kendall is the best correlation method for alignment") is a list
// of comparisons "A beats B" on one task (alignment or similarity). A side of
// a comparison is one metric or the mean of several (a mean row of Table 1).
// For each comparison the difference is taken so that a positive value
// favours A in both columns:
//
//   overlap difference = overlap(B) - overlap(A)   (overlap: lower is better)
//   MAP difference     = MAP(A) - MAP(B)           (MAP: higher is better)
//
// Its 95% interval is the percentile interval of the per-replicate
// differences, both sides evaluated on the SAME bootstrap resample of
// movements (the replicates stored in ComparisonResult, i.e. the very
// resamples behind Table 1's intervals). Verdicts:
//
//   column:     holds when the interval lies above 0, reversed when below 0,
//               not separated when it contains 0 (an interval [0, 0], e.g.
//               a metric against itself, is not separated);
//   comparison: holds when BOTH columns hold, reversed when both are
//               reversed, not separated otherwise (one column does not
//               suffice: the paper states its conclusions on both tests);
//   claim:      reversed when any comparison is reversed, holds when every
//               comparison holds, not separated otherwise.
//
// Without bootstrap replicates every verdict is kUntested.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/eval/bootstrap.h"
#include "motionsim/eval/evaluation.h"
#include "motionsim/metrics/metric.h"

namespace motionsim {

// One side of a comparison: a metric, or the mean of several metrics'
// statistics (per replicate too, as Table 1's mean rows).
struct ClaimSide {
  std::string key;              // metric name, or "mean-kendall", "mean-correlation", ...
  std::string label;            // for display: "Kendall mean"; empty for a single metric
  std::vector<Metric> metrics;  // one, or the members of the mean
  bool is_mean() const { return !label.empty(); }
};

struct ClaimComparison {
  ClaimSide a;  // expected to be better
  ClaimSide b;
};

struct Claim {
  std::string key;        // "kendall-best-correlation"
  std::string statement;  // "Kendall is the best correlation method"
  Comparison task = Comparison::kAlignment;
  std::vector<ClaimComparison> comparisons;
};

// The paper's conclusions (sections 5 and 6), in this order:
//   rank-beats-pearson            alignment: Spearman and Kendall beat
//                                 Pearson on each parameterisation (10);
//   rank-beats-pearson-means      alignment: Spearman mean and Kendall mean
//                                 beat Pearson mean (2);
//   kendall-best-correlation      alignment: Kendall mean beats Pearson mean
//                                 and Spearman mean (2);
//   displacement-kendall-best     alignment: kendall-displacement beats each
//                                 other metric (18);
//   correlation-beats-distance    alignment: the mean of the 15 correlation
//                                 metrics beats the mean of the 4 distances (1);
//   angular-beats-correlations    similarity: angular beats each of the 15
//                                 correlation metrics (15);
//   position-beats-correlations   similarity: position beats each (15);
//   velocity-worst-alignment      alignment: every other metric beats
//                                 velocity (18);
//   velocity-worst-similarity     similarity: the same (18).
// Mean sides are over the metrics named; a comparison needing a metric that
// was not evaluated is dropped by test_claims.
std::vector<Claim> paper_claims();

enum class Verdict : unsigned char { kHolds, kNotSeparated, kReversed, kUntested };
std::string_view verdict_name(Verdict verdict);  // "holds", "not separated", "reversed", "untested"

// Verdict of one interval on a difference oriented so that positive favours
// the claim (see the header comment); kUntested for NaN bounds.
Verdict interval_verdict(const ConfidenceInterval& ci);
// Both columns must agree: see the header comment.
Verdict combine_columns(Verdict overlap, Verdict map);

struct PairedDifference {
  double value = 0.0;     // on the full sample
  ConfidenceInterval ci;  // NaN bounds without replicates
  Verdict verdict = Verdict::kUntested;
};

// The paired difference of two statistics over shared replicates:
// value = a_value - b_value, replicate r = a_replicates[r] - b_replicates[r]
// (NaN replicates, where a resample left a set empty, are skipped). The
// replicate vectors must have the same length (the same resamples).
PairedDifference paired_difference(double a_value, std::span<const double> a_replicates,
                                   double b_value, std::span<const double> b_replicates);

// A side's statistic (overlap or MAP) for a task: the metric's value, or the
// mean of its metrics' values, with per-replicate values likewise. Returns
// false when a metric of the side is not in `result`.
struct SideStatistic {
  double value = 0.0;
  std::vector<double> replicates;
};
bool side_statistic(const EvaluationResult& result, const ClaimSide& side, Comparison task,
                    bool is_map, SideStatistic& out);

struct ComparisonTest {
  ClaimComparison comparison;
  PairedDifference overlap;  // overlap(B) - overlap(A)
  PairedDifference map;      // MAP(A) - MAP(B)
  Verdict verdict = Verdict::kUntested;
};

struct ClaimResult {
  Claim claim;  // with only the comparisons that could be tested
  std::vector<ComparisonTest> comparisons;
  Verdict verdict = Verdict::kUntested;
  int holds = 0, not_separated = 0, reversed = 0;  // comparison verdict counts
};

// Tests each claim on an evaluation. Comparisons whose metrics were not all
// evaluated are dropped, and claims left without comparisons are omitted.
// Deterministic: depends only on the result (its seed and replicates), not
// on threads.
std::vector<ClaimResult> test_claims(const EvaluationResult& result, std::span<const Claim> claims);
inline std::vector<ClaimResult> test_claims(const EvaluationResult& result) {
  const std::vector<Claim> claims = paper_claims();
  return test_claims(result, claims);
}

}  // namespace motionsim
