#pragma once
// The paper's tables from an evaluation: Table 1 (overlap and MAP of every
// metric for alignment and similarity, with mean rows), Tables 2 and 3
// (per-frame time of each metric), as Markdown and as one JSON document.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "motionsim/eval/evaluation.h"

namespace motionsim {

// One row of Table 1: a metric, or the mean of several (per
// parameterisation, per correlation method).
struct Table1Row {
  std::string label;  // "Euler Pearson", "Euler mean", "Kendall mean", "Angular distance"
  std::string key;    // metric name, or "mean-euler", "mean-kendall"
  bool is_mean = false;
  // By Comparison; overlap and MAP with 95% bootstrap intervals. A mean
  // row's interval is the percentile interval of the replicate means (all
  // metrics are scored on the same resamples).
  std::array<StatisticWithCi, 2> overlap;
  std::array<StatisticWithCi, 2> map;
};

// Rows in the paper's order: per parameterisation its three correlation
// metrics then their mean; then one mean per correlation method; then the
// four distance metrics. Rows whose metrics were not evaluated are left out
// (a mean row needs at least one of its metrics).
std::vector<Table1Row> table1_rows(const EvaluationResult& result);

// Markdown: columns alignment overlap, alignment MAP, similarity overlap,
// similarity MAP, each "value [low, high]"; the best metric row of each
// column in bold (lowest overlap, highest MAP).
std::string table1_markdown(const EvaluationResult& result);

// Tables 2 and 3: microseconds per frame measured in this run, with the
// paper's values beside them. Empty string when timing was not measured.
std::string timing_tables_markdown(const EvaluationResult& result);

// The text report of `evaluate` (stdout, and table1.md of --report): per
// run a heading "Table 1 (N movements, UTW mode)", Table 1 and the claims
// (report/claims_table.h); with several runs then the claims' verdicts by
// mode; last Tables 2-3 of the first run (when timing was measured).
std::string evaluation_markdown(std::span<const EvaluationResult> runs);

// The whole result as JSON text: pairs, metrics, means, normality, timing
// (with the run's wall time; the only part that varies between identical
// runs), warnings, settings, claims (eval/claims.h).
std::string evaluation_json(const EvaluationResult& result);
// Several runs of one data set under different UTW modes (`--utw both`):
// {"utw_modes": [...], "runs": [one document as above per mode],
//  "claims_by_mode": [{key, statement, verdicts: {mode: verdict}}]}.
// One run gives exactly evaluation_json(run).
std::string evaluation_json(std::span<const EvaluationResult> runs);

// One score of one pair in one data set, as the tests used it (normalised
// for distances) beside the pair's raw score.
struct ScoreRecord {
  PairSet set = PairSet::kAligned;
  std::string a, b;  // clip display names
  std::string metric;
  double score = 0.0;
  double raw_score = 0.0;
};
// Per metric (in result order), per data set, per member pair.
std::vector<ScoreRecord> score_records(const EvaluationResult& result);

// score_records as CSV: set,a,b,metric,score,raw_score.
std::string scores_csv(const EvaluationResult& result);

// Display names: "Euler", "Displacement vector", ..., "Pearson", "Angular distance".
std::string metric_label(const Metric& metric);
std::string parameterisation_label(Parameterisation p);
std::string method_label(CorrelationMethod method);

}  // namespace motionsim
