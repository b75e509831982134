#include "motionsim/eval/claims.h"

#include <cmath>
#include <limits>

namespace motionsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr DistanceKind kDistances[] = {DistanceKind::kAngular, DistanceKind::kPosition,
                                       DistanceKind::kVelocity, DistanceKind::kPointCloud};

ClaimSide single(const Metric& metric) { return {metric.name(), "", {metric}}; }

ClaimSide method_mean(CorrelationMethod method) {
  ClaimSide side;
  side.key = "mean-" + std::string(correlation_method_name(method));
  const std::string_view name = method == CorrelationMethod::kPearson    ? "Pearson"
                                : method == CorrelationMethod::kSpearman ? "Spearman"
                                                                         : "Kendall";
  side.label = std::string(name) + " mean";
  for (Parameterisation p : kAllParameterisations)
    side.metrics.push_back(Metric::correlation(method, p));
  return side;
}

ClaimSide correlation_mean() {
  ClaimSide side{"mean-correlation", "Correlation mean (15 metrics)", {}};
  for (const Metric& metric : Metric::all()) {
    if (metric.is_correlation()) side.metrics.push_back(metric);
  }
  return side;
}

ClaimSide distance_mean() {
  ClaimSide side{"mean-distance", "Distance mean (4 metrics)", {}};
  for (DistanceKind kind : kDistances) side.metrics.push_back(Metric::distance(kind));
  return side;
}

// `metric` against every other of the 19; `metric_first`: the metric is A.
std::vector<ClaimComparison> against_all_others(const Metric& metric, bool metric_first) {
  std::vector<ClaimComparison> out;
  for (const Metric& other : Metric::all()) {
    if (other == metric) continue;
    out.push_back(metric_first ? ClaimComparison{single(metric), single(other)}
                               : ClaimComparison{single(other), single(metric)});
  }
  return out;
}

std::vector<ClaimComparison> against_correlations(const Metric& metric) {
  std::vector<ClaimComparison> out;
  for (const Metric& other : Metric::all()) {
    if (other.is_correlation()) out.push_back({single(metric), single(other)});
  }
  return out;
}

const MetricResult* find(const EvaluationResult& result, const Metric& metric) {
  for (const MetricResult& m : result.metrics) {
    if (m.metric == metric) return &m;
  }
  return nullptr;
}

bool all_present(const EvaluationResult& result, const ClaimSide& side) {
  for (const Metric& metric : side.metrics) {
    if (!find(result, metric)) return false;
  }
  return !side.metrics.empty();
}

}  // namespace

std::vector<Claim> paper_claims() {
  std::vector<Claim> claims;
  const Metric displacement_kendall =
      Metric::correlation(CorrelationMethod::kKendall, Parameterisation::kDisplacement);
  const Metric velocity = Metric::distance(DistanceKind::kVelocity);
  {
    Claim claim{"rank-beats-pearson",
                "Rank correlations (Spearman, Kendall) beat Pearson for alignment, on each "
                "parameterisation",
                Comparison::kAlignment,
                {}};
    for (Parameterisation p : kAllParameterisations) {
      for (CorrelationMethod rank : {CorrelationMethod::kSpearman, CorrelationMethod::kKendall}) {
        claim.comparisons.push_back({single(Metric::correlation(rank, p)),
                                     single(Metric::correlation(CorrelationMethod::kPearson, p))});
      }
    }
    claims.push_back(std::move(claim));
  }
  claims.push_back(
      {"rank-beats-pearson-means",
       "Rank correlations beat Pearson for alignment, on the means over parameterisations",
       Comparison::kAlignment,
       {{method_mean(CorrelationMethod::kSpearman), method_mean(CorrelationMethod::kPearson)},
        {method_mean(CorrelationMethod::kKendall), method_mean(CorrelationMethod::kPearson)}}});
  claims.push_back(
      {"kendall-best-correlation",
       "Kendall is the best correlation method for alignment (means over parameterisations)",
       Comparison::kAlignment,
       {{method_mean(CorrelationMethod::kKendall), method_mean(CorrelationMethod::kPearson)},
        {method_mean(CorrelationMethod::kKendall), method_mean(CorrelationMethod::kSpearman)}}});
  claims.push_back({"displacement-kendall-best",
                    "Displacement vector + Kendall is the best alignment metric",
                    Comparison::kAlignment, against_all_others(displacement_kendall, true)});
  claims.push_back({"correlation-beats-distance",
                    "Correlation beats distance for alignment (mean of the correlation metrics "
                    "against mean of the "
                    "distances)",
                    Comparison::kAlignment,
                    {{correlation_mean(), distance_mean()}}});
  claims.push_back({"angular-beats-correlations",
                    "Angular distance beats every correlation metric for similarity",
                    Comparison::kSimilarity,
                    against_correlations(Metric::distance(DistanceKind::kAngular))});
  claims.push_back({"position-beats-correlations",
                    "Positional distance beats every correlation metric for similarity",
                    Comparison::kSimilarity,
                    against_correlations(Metric::distance(DistanceKind::kPosition))});
  claims.push_back({"velocity-worst-alignment", "Positional velocity is the worst alignment metric",
                    Comparison::kAlignment, against_all_others(velocity, false)});
  claims.push_back({"velocity-worst-similarity",
                    "Positional velocity is the worst similarity metric", Comparison::kSimilarity,
                    against_all_others(velocity, false)});
  return claims;
}

std::string_view verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::kHolds:
      return "holds";
    case Verdict::kNotSeparated:
      return "not separated";
    case Verdict::kReversed:
      return "reversed";
    case Verdict::kUntested:
      return "untested";
  }
  return "?";
}

Verdict interval_verdict(const ConfidenceInterval& ci) {
  if (std::isnan(ci.low) || std::isnan(ci.high)) return Verdict::kUntested;
  if (ci.low > 0.0) return Verdict::kHolds;
  if (ci.high < 0.0) return Verdict::kReversed;
  return Verdict::kNotSeparated;
}

Verdict combine_columns(Verdict overlap, Verdict map) {
  if (overlap == Verdict::kUntested || map == Verdict::kUntested) return Verdict::kUntested;
  if (overlap == map) return overlap;  // both hold, both reversed, or both not separated
  return Verdict::kNotSeparated;
}

PairedDifference paired_difference(double a_value, std::span<const double> a_replicates,
                                   double b_value, std::span<const double> b_replicates) {
  PairedDifference out;
  out.value = a_value - b_value;
  out.ci = {kNaN, kNaN};
  if (!a_replicates.empty() && a_replicates.size() == b_replicates.size()) {
    std::vector<double> differences(a_replicates.size());
    // NaN - x is NaN: percentile_interval skips the resamples that left a set empty.
    for (std::size_t r = 0; r < differences.size(); ++r)
      differences[r] = a_replicates[r] - b_replicates[r];
    out.ci = percentile_interval(differences);
  }
  out.verdict = interval_verdict(out.ci);
  return out;
}

bool side_statistic(const EvaluationResult& result, const ClaimSide& side, Comparison task,
                    bool is_map, SideStatistic& out) {
  out = {};
  if (!all_present(result, side)) return false;
  const double n = static_cast<double>(side.metrics.size());
  for (std::size_t k = 0; k < side.metrics.size(); ++k) {
    const ComparisonResult& c = find(result, side.metrics[k])->of(task);
    const std::vector<double>& replicates = is_map ? c.map_replicates : c.overlap_replicates;
    out.value += (is_map ? c.map.value : c.overlap.value) / n;
    if (k == 0) out.replicates.assign(replicates.size(), 0.0);
    if (replicates.size() != out.replicates.size())
      out.replicates.clear();  // not the same resamples: no interval
    for (std::size_t r = 0; r < out.replicates.size(); ++r) out.replicates[r] += replicates[r] / n;
  }
  return true;
}

std::vector<ClaimResult> test_claims(const EvaluationResult& result,
                                     std::span<const Claim> claims) {
  std::vector<ClaimResult> out;
  for (const Claim& claim : claims) {
    ClaimResult tested;
    tested.claim = claim;
    tested.claim.comparisons.clear();
    for (const ClaimComparison& comparison : claim.comparisons) {
      SideStatistic a_overlap, b_overlap, a_map, b_map;
      if (!side_statistic(result, comparison.a, claim.task, false, a_overlap) ||
          !side_statistic(result, comparison.b, claim.task, false, b_overlap) ||
          !side_statistic(result, comparison.a, claim.task, true, a_map) ||
          !side_statistic(result, comparison.b, claim.task, true, b_map)) {
        continue;
      }
      ComparisonTest test;
      test.comparison = comparison;
      // Lower overlap is better: B - A; higher MAP is better: A - B.
      test.overlap = paired_difference(b_overlap.value, b_overlap.replicates, a_overlap.value,
                                       a_overlap.replicates);
      test.map = paired_difference(a_map.value, a_map.replicates, b_map.value, b_map.replicates);
      test.verdict = combine_columns(test.overlap.verdict, test.map.verdict);
      tested.claim.comparisons.push_back(comparison);
      tested.comparisons.push_back(std::move(test));
    }
    if (tested.comparisons.empty()) continue;
    bool untested = false;
    for (const ComparisonTest& test : tested.comparisons) {
      switch (test.verdict) {
        case Verdict::kHolds:
          ++tested.holds;
          break;
        case Verdict::kNotSeparated:
          ++tested.not_separated;
          break;
        case Verdict::kReversed:
          ++tested.reversed;
          break;
        case Verdict::kUntested:
          untested = true;
          break;
      }
    }
    const int count = static_cast<int>(tested.comparisons.size());
    tested.verdict = untested                ? Verdict::kUntested
                     : tested.reversed > 0   ? Verdict::kReversed
                     : tested.holds == count ? Verdict::kHolds
                                             : Verdict::kNotSeparated;
    out.push_back(std::move(tested));
  }
  return out;
}

}  // namespace motionsim
