#include "motionsim/report/table1.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "motionsim/report/claims_table.h"
#include "report/claims_parts.h"
#include "report/number_format.h"

namespace motionsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr Comparison kComparisons[] = {Comparison::kAlignment, Comparison::kSimilarity};

// Mean of several metrics' values, and the interval of the mean over the
// shared bootstrap replicates.
StatisticWithCi mean_statistic(const std::vector<const MetricResult*>& members, Comparison c,
                               bool is_map) {
  StatisticWithCi out;
  double sum = 0.0;
  for (const MetricResult* m : members) sum += is_map ? m->of(c).map.value : m->of(c).overlap.value;
  out.value = sum / static_cast<double>(members.size());
  const auto& first =
      is_map ? members[0]->of(c).map_replicates : members[0]->of(c).overlap_replicates;
  std::vector<double> replicate_means(first.size(), 0.0);
  for (const MetricResult* m : members) {
    const auto& reps = is_map ? m->of(c).map_replicates : m->of(c).overlap_replicates;
    for (std::size_t r = 0; r < replicate_means.size(); ++r) replicate_means[r] += reps[r];
  }
  for (double& v : replicate_means) v /= static_cast<double>(members.size());
  out.ci = replicate_means.empty() ? ConfidenceInterval{kNaN, kNaN}
                                   : percentile_interval(replicate_means);
  return out;
}

Table1Row metric_row(const MetricResult& m) {
  Table1Row row;
  row.label = m.metric.is_distance() ? metric_label(m.metric)
                                     : parameterisation_label(m.metric.parameterisation()) + " " +
                                           method_label(m.metric.method());
  row.key = m.metric.name();
  for (Comparison c : kComparisons) {
    row.overlap[static_cast<int>(c)] = m.of(c).overlap;
    row.map[static_cast<int>(c)] = m.of(c).map;
  }
  return row;
}

Table1Row mean_row(const std::string& label, const std::string& key,
                   const std::vector<const MetricResult*>& members) {
  Table1Row row;
  row.label = label;
  row.key = key;
  row.is_mean = true;
  for (Comparison c : kComparisons) {
    row.overlap[static_cast<int>(c)] = mean_statistic(members, c, false);
    row.map[static_cast<int>(c)] = mean_statistic(members, c, true);
  }
  return row;
}

const MetricResult* find(const EvaluationResult& result, const Metric& metric) {
  for (const MetricResult& m : result.metrics) {
    if (m.metric == metric) return &m;
  }
  return nullptr;
}

std::string fixed(double value, int digits = 3) { return detail::format_fixed(value, digits); }

std::string cell(const StatisticWithCi& s, bool best) {
  std::string text = best ? "**" + fixed(s.value) + "**" : fixed(s.value);
  if (std::isfinite(s.ci.low)) text += " [" + fixed(s.ci.low) + ", " + fixed(s.ci.high) + "]";
  return text;
}

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json statistic_json(const StatisticWithCi& overlap, const StatisticWithCi& map) {
  return {{"overlap", number(overlap.value)},
          {"overlap_ci", {number(overlap.ci.low), number(overlap.ci.high)}},
          {"map", number(map.value)},
          {"map_ci", {number(map.ci.low), number(map.ci.high)}}};
}

nlohmann::json normality_json(const NormalityResult& r) {
  return {{"statistic", number(r.statistic)},
          {"p", number(r.p_value)},
          {"valid", r.valid},
          {"passes", r.passes()}};
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string parameterisation_label(Parameterisation p) {
  switch (p) {
    case Parameterisation::kEuler:
      return "Euler";
    case Parameterisation::kQuaternion:
      return "Quaternion";
    case Parameterisation::kMatrix:
      return "Matrix";
    case Parameterisation::kDisplacement:
      return "Displacement vector";
    case Parameterisation::kLogmap:
      return "Logarithmic map";
  }
  return "?";
}

std::string method_label(CorrelationMethod m) {
  switch (m) {
    case CorrelationMethod::kPearson:
      return "Pearson";
    case CorrelationMethod::kSpearman:
      return "Spearman";
    case CorrelationMethod::kKendall:
      return "Kendall";
  }
  return "?";
}

std::string metric_label(const Metric& metric) {
  if (metric.is_correlation()) {
    return parameterisation_label(metric.parameterisation()) + " " + method_label(metric.method());
  }
  switch (metric.distance_kind()) {
    case DistanceKind::kAngular:
      return "Angular distance";
    case DistanceKind::kPosition:
      return "Positional distance";
    case DistanceKind::kVelocity:
      return "Positional velocity";
    case DistanceKind::kPointCloud:
      return "Point cloud";
  }
  return "?";
}

std::vector<Table1Row> table1_rows(const EvaluationResult& result) {
  std::vector<Table1Row> rows;
  for (Parameterisation p : kAllParameterisations) {
    std::vector<const MetricResult*> members;
    for (CorrelationMethod method : kAllCorrelationMethods) {
      if (const MetricResult* m = find(result, Metric::correlation(method, p))) {
        rows.push_back(metric_row(*m));
        members.push_back(m);
      }
    }
    if (!members.empty()) {
      rows.push_back(mean_row(parameterisation_label(p) + " mean",
                              "mean-" + std::string(parameterisation_name(p)), members));
    }
  }
  for (CorrelationMethod method : kAllCorrelationMethods) {
    std::vector<const MetricResult*> members;
    for (Parameterisation p : kAllParameterisations) {
      if (const MetricResult* m = find(result, Metric::correlation(method, p)))
        members.push_back(m);
    }
    if (!members.empty()) {
      rows.push_back(mean_row(method_label(method) + " mean",
                              "mean-" + std::string(correlation_method_name(method)), members));
    }
  }
  for (DistanceKind kind : {DistanceKind::kAngular, DistanceKind::kPosition,
                            DistanceKind::kVelocity, DistanceKind::kPointCloud}) {
    if (const MetricResult* m = find(result, Metric::distance(kind)))
      rows.push_back(metric_row(*m));
  }
  return rows;
}

std::string table1_markdown(const EvaluationResult& result) {
  const std::vector<Table1Row> rows = table1_rows(result);
  // Best metric row per column (mean rows do not compete).
  int best[4] = {-1, -1, -1, -1};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].is_mean) continue;
    for (int c = 0; c < 2; ++c) {
      const double overlap = rows[i].overlap[c].value, map = rows[i].map[c].value;
      if (std::isfinite(overlap) &&
          (best[2 * c] < 0 || overlap < rows[best[2 * c]].overlap[c].value)) {
        best[2 * c] = static_cast<int>(i);
      }
      if (std::isfinite(map) && (best[2 * c + 1] < 0 || map > rows[best[2 * c + 1]].map[c].value)) {
        best[2 * c + 1] = static_cast<int>(i);
      }
    }
  }
  std::ostringstream out;
  out << "| Metric | Alignment overlap | Alignment MAP | Similarity overlap | Similarity MAP |\n"
      << "|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Table1Row& row = rows[i];
    out << "| " << (row.is_mean ? "*" + row.label + "*" : row.label);
    for (int c = 0; c < 2; ++c) {
      out << " | " << cell(row.overlap[c], best[2 * c] == static_cast<int>(i));
      out << " | " << cell(row.map[c], best[2 * c + 1] == static_cast<int>(i));
    }
    out << " |\n";
  }
  out << "\nOverlap: lower is better; MAP: higher is better; best metric of each column in bold; "
      << "[low, high]: 95% bootstrap interval over movements";
  if (result.bootstrap > 0)
    out << " (" << result.bootstrap << " resamples, seed " << result.seed << ")";
  out << ".\n";
  return out.str();
}

std::string timing_tables_markdown(const EvaluationResult& result) {
  if (result.timing.empty()) return {};
  auto find_timing = [&](const Metric& metric) -> const MetricTiming* {
    for (const MetricTiming& t : result.timing) {
      if (t.metric == metric) return &t;
    }
    return nullptr;
  };
  auto time_cell = [](const MetricTiming* t, const Metric& metric) {
    if (!t) return std::string("-");
    return fixed(t->mean_us_per_frame, 2) + " (paper " + fixed(paper_us_per_frame(metric), 0) + ")";
  };
  std::ostringstream out;
  out << "Table 2: microseconds per frame, correlation metrics (this run; paper's value in "
         "brackets)\n\n"
      << "| Rotation parameter | Pearson | Spearman | Kendall |\n|---|---|---|---|\n";
  for (Parameterisation p : kAllParameterisations) {
    out << "| " << parameterisation_label(p);
    for (CorrelationMethod m : kAllCorrelationMethods) {
      const Metric metric = Metric::correlation(m, p);
      out << " | " << time_cell(find_timing(metric), metric);
    }
    out << " |\n";
  }
  out << "\nTable 3: microseconds per frame, distance metrics\n\n| Distance metric | Time "
         "|\n|---|---|\n";
  for (DistanceKind kind : {DistanceKind::kAngular, DistanceKind::kPosition,
                            DistanceKind::kVelocity, DistanceKind::kPointCloud}) {
    const Metric metric = Metric::distance(kind);
    out << "| " << metric_label(metric) << " | " << time_cell(find_timing(metric), metric)
        << " |\n";
  }
  out << "\nMean over " << result.timing_frames
      << " frames of take pairs, one thread, a fresh scorer per metric (parameterisation "
         "included).\n";
  return out.str();
}

std::string evaluation_markdown(std::span<const EvaluationResult> runs) {
  std::ostringstream out;
  for (const EvaluationResult& run : runs) {
    out << "Table 1 (" << run.movements.size() << " movements, UTW " << utw_mode_name(run.utw)
        << ")\n\n"
        << table1_markdown(run) << '\n'
        << claims_markdown(run) << '\n';
  }
  if (runs.size() > 1) out << claims_summary_markdown(runs) << '\n';
  if (!runs.empty()) {
    const std::string timing = timing_tables_markdown(runs.front());
    if (!timing.empty()) out << timing;
  }
  return out.str();
}

namespace {

nlohmann::json evaluation_document(const EvaluationResult& result) {
  nlohmann::json json;
  json["settings"] = {{"utw", std::string(utw_mode_name(result.utw))},
                      {"bootstrap", result.bootstrap},
                      {"seed", result.seed},
                      {"bootstrap_map_pool_limit", kBootstrapMapPoolLimit},
                      {"joints", result.joint_names}};
  nlohmann::json movements = nlohmann::json::array();
  for (const Movement& m : result.movements)
    movements.push_back({{"name", m.name}, {"takes", m.takes}});
  json["movements"] = movements;
  // The design behind the pairs: per movement the takes used (in triplets)
  // and those skipped, with why.
  nlohmann::json library;
  library["takes_used"] = result.take_paths.size();
  library["triplets"] = result.triplets.size();
  const auto skipped_json = [](const Movement& m) {
    nlohmann::json skipped = nlohmann::json::array();
    for (const SkippedTake& take : m.skipped)
      skipped.push_back({{"file", take.file}, {"reason", take.reason}});
    return skipped;
  };
  nlohmann::json per_movement = nlohmann::json::array();
  std::vector<int> triplets_of(result.movements.size(), 0);
  for (const TakeTriplet& triplet : result.triplets) ++triplets_of[triplet.movement];
  for (std::size_t m = 0; m < result.movements.size(); ++m) {
    const Movement& movement = result.movements[m];
    per_movement.push_back({{"name", movement.name},
                            {"takes_used", movement.takes.size()},
                            {"triplets", triplets_of[m]},
                            {"skipped", skipped_json(movement)}});
  }
  for (const Movement& movement : result.skipped_movements) {
    per_movement.push_back({{"name", movement.name},
                            {"takes_used", 0},
                            {"triplets", 0},
                            {"skipped", skipped_json(movement)}});
  }
  library["movements"] = per_movement;
  json["library"] = library;
  json["pairs"] = nlohmann::json::object();
  for (PairSet set : kAllPairSets)
    json["pairs"][std::string(pair_set_name(set))] = result.sets.of(set).size();
  json["metrics"] = nlohmann::json::object();
  json["normality"] = nlohmann::json::object();
  for (const MetricResult& m : result.metrics) {
    nlohmann::json entry;
    for (Comparison c : kComparisons) {
      const ComparisonResult& r = m.of(c);
      nlohmann::json s = statistic_json(r.overlap, r.map);
      s["mean_more_similar_set"] = number(r.mean_first);
      s["mean_other_set"] = number(r.mean_second);
      s["expected_direction"] = r.expected_direction;
      entry[std::string(comparison_name(c))] = s;
    }
    json["metrics"][m.metric.name()] = entry;
    nlohmann::json normality;
    for (PairSet set : kAllPairSets) {
      const NormalityOfSet& n = m.normality[static_cast<int>(set)];
      normality[std::string(pair_set_name(set))] = {
          {"n", m.scores[static_cast<int>(set)].size()},
          {"shapiro_wilk", normality_json(n.shapiro_wilk)},
          {"dagostino_skew", normality_json(n.skew)},
          {"dagostino_kurtosis", normality_json(n.kurtosis)}};
    }
    json["normality"][m.metric.name()] = normality;
  }
  json["means"] = nlohmann::json::object();
  for (const Table1Row& row : table1_rows(result)) {
    if (!row.is_mean) continue;
    json["means"][row.key] = {{"label", row.label},
                              {"alignment", statistic_json(row.overlap[0], row.map[0])},
                              {"similarity", statistic_json(row.overlap[1], row.map[1])}};
  }
  nlohmann::json timing = {{"seconds", result.seconds}, {"frames_timed", result.timing_frames}};
  timing["stages"] = nlohmann::json::object();
  for (const auto& [stage, seconds] : result.stage_seconds) timing["stages"][stage] = seconds;
  timing["metrics"] = nlohmann::json::object();
  for (const MetricTiming& t : result.timing) {
    timing["metrics"][t.metric.name()] = {{"us_per_frame", t.mean_us_per_frame},
                                          {"min_us_per_frame", t.min_us_per_frame},
                                          {"paper_us_per_frame", paper_us_per_frame(t.metric)}};
  }
  json["timing"] = timing;
  json["warnings"] = result.warnings;
  nlohmann::json details = nlohmann::json::array();
  for (const EvaluationWarning& w : result.warning_details)
    details.push_back({{"kind", w.kind}, {"count", w.names.size()}, {"names", w.names}});
  json["warning_details"] = details;
  json["claims"] = detail::claims_json(test_claims(result));
  return json;
}

}  // namespace

std::string evaluation_json(const EvaluationResult& result) {
  return evaluation_document(result).dump(2) + "\n";
}

std::string evaluation_json(std::span<const EvaluationResult> runs) {
  if (runs.size() == 1) return evaluation_json(runs.front());
  nlohmann::json json;
  json["utw_modes"] = nlohmann::json::array();
  json["runs"] = nlohmann::json::array();
  for (const EvaluationResult& run : runs) {
    json["utw_modes"].push_back(std::string(utw_mode_name(run.utw)));
    json["runs"].push_back(evaluation_document(run));
  }
  // Each claim's verdict per mode, for a side-by-side glance.
  nlohmann::json by_mode = nlohmann::json::array();
  std::vector<std::vector<ClaimResult>> tested;
  for (const EvaluationResult& run : runs) tested.push_back(test_claims(run));
  for (const ClaimResult& claim : tested.front()) {
    nlohmann::json verdicts = nlohmann::json::object();
    for (std::size_t r = 0; r < runs.size(); ++r) {
      for (const ClaimResult& c : tested[r]) {
        if (c.claim.key == claim.claim.key)
          verdicts[std::string(utw_mode_name(runs[r].utw))] = verdict_name(c.verdict);
      }
    }
    by_mode.push_back(
        {{"key", claim.claim.key}, {"statement", claim.claim.statement}, {"verdicts", verdicts}});
  }
  json["claims_by_mode"] = by_mode;
  return json.dump(2) + "\n";
}

std::vector<ScoreRecord> score_records(const EvaluationResult& result) {
  std::vector<ScoreRecord> out;
  for (const MetricResult& m : result.metrics) {
    const std::string metric = m.metric.name();
    for (PairSet set : kAllPairSets) {
      const std::vector<int>& members = result.sets.of(set);
      const std::vector<double>& scores = m.scores[static_cast<int>(set)];
      for (std::size_t i = 0; i < members.size(); ++i) {
        const ClipPair& pair = result.sets.pairs[members[i]];
        out.push_back({set, result.clip_name(pair.a), result.clip_name(pair.b), metric, scores[i],
                       m.raw[members[i]]});
      }
    }
  }
  return out;
}

std::string scores_csv(const EvaluationResult& result) {
  std::ostringstream out;
  out.precision(17);
  out << "set,a,b,metric,score,raw_score\n";
  for (const ScoreRecord& record : score_records(result)) {
    out << pair_set_name(record.set) << ',' << csv_field(record.a) << ',' << csv_field(record.b)
        << ',' << record.metric << ',' << record.score << ',' << record.raw_score << '\n';
  }
  return out.str();
}

}  // namespace motionsim
