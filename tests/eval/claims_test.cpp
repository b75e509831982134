#include "motionsim/eval/claims.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <functional>
#include <limits>

#include "motionsim/eval/pair_sets.h"
#include "motionsim/report/table1.h"

namespace motionsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMovements = 6;

// Score of the k-th pair of a set within one movement; `slot` shifts a
// movement's scores so that every score of a set is distinct.
//  perfect: Aligned pairs 0.8.., Non-aligned 0.1..: every Aligned score above
//           every Non-aligned one;
//  mixed:   both sets interleaved around 0.3.
enum class Pattern { kPerfect, kMixed };
double pattern_score(Pattern pattern, bool aligned, int slot, int k) {
  const double base = 0.01 * slot + 0.001 * k;
  if (pattern == Pattern::kPerfect) return (aligned ? 0.8 : 0.1) + base;
  return 0.3 + base + (aligned ? 0.0 : 0.0005);
}

// Raw scores per distinct pair: Aligned and Non-aligned pairs of movement m
// follow pattern_of(m) with slot slot_of(m); the other pairs (Similar only,
// Dissimilar) get distinct filler values.
std::vector<double> raw_scores(const PairSets& sets, const std::function<Pattern(int)>& pattern_of,
                               const std::function<int(int)>& slot_of) {
  std::vector<double> raw(sets.pairs.size());
  for (std::size_t p = 0; p < raw.size(); ++p) raw[p] = 0.5 + 1e-5 * static_cast<double>(p);
  for (PairSet set : {PairSet::kAligned, PairSet::kNonAligned}) {
    std::vector<int> seen(kMovements, 0);
    for (int member : sets.of(set)) {
      const int m = sets.movement_of(sets.pairs[member].a);
      raw[member] = pattern_score(pattern_of(m), set == PairSet::kAligned, slot_of(m), seen[m]++);
    }
  }
  return raw;
}

const Metric kA = Metric::correlation(CorrelationMethod::kPearson, Parameterisation::kEuler);
const Metric kB = Metric::correlation(CorrelationMethod::kSpearman, Parameterisation::kEuler);

// An evaluation of two metrics on six movements, with `replicates`
// bootstrap resamples of seed `seed`.
EvaluationResult two_metrics(const std::vector<double>& raw_a, const std::vector<double>& raw_b,
                             int replicates = 400, std::uint64_t seed = 1) {
  EvaluationResult result;
  result.sets = build_pair_sets(kMovements);
  result.movements.resize(kMovements);
  result.bootstrap = replicates;
  result.seed = seed;
  const auto counts = draw_movement_counts(kMovements, replicates, seed);
  result.metrics.push_back(test_metric(kA, result.sets, raw_a, {}, counts));
  result.metrics.push_back(test_metric(kB, result.sets, raw_b, {}, counts));
  return result;
}

std::vector<double> all_movements(const PairSets& sets, Pattern pattern) {
  return raw_scores(
      sets, [=](int) { return pattern; }, [](int m) { return m; });
}

Claim a_beats_b(const Metric& a, const Metric& b) {
  return {
      "test", "A beats B", Comparison::kAlignment, {{{a.name(), "", {a}}, {b.name(), "", {b}}}}};
}

ComparisonTest only_comparison(const EvaluationResult& result, const Claim& claim) {
  const std::vector<ClaimResult> tested = test_claims(result, std::span(&claim, 1));
  EXPECT_EQ(tested.size(), 1u);
  EXPECT_EQ(tested.at(0).comparisons.size(), 1u);
  return tested.at(0).comparisons.at(0);
}

TEST(Claims, VerdictOfAnInterval) {
  EXPECT_EQ(interval_verdict({0.01, 0.2}), Verdict::kHolds);
  EXPECT_EQ(interval_verdict({-0.2, -0.01}), Verdict::kReversed);
  EXPECT_EQ(interval_verdict({-0.1, 0.1}), Verdict::kNotSeparated);
  EXPECT_EQ(interval_verdict({0.0, 0.1}), Verdict::kNotSeparated);  // touching 0 is not above it
  EXPECT_EQ(interval_verdict({0.0, 0.0}), Verdict::kNotSeparated);
  EXPECT_EQ(interval_verdict({kNaN, kNaN}), Verdict::kUntested);
}

TEST(Claims, BothColumnsMustAgree) {
  EXPECT_EQ(combine_columns(Verdict::kHolds, Verdict::kHolds), Verdict::kHolds);
  EXPECT_EQ(combine_columns(Verdict::kReversed, Verdict::kReversed), Verdict::kReversed);
  EXPECT_EQ(combine_columns(Verdict::kHolds, Verdict::kNotSeparated), Verdict::kNotSeparated);
  EXPECT_EQ(combine_columns(Verdict::kNotSeparated, Verdict::kHolds), Verdict::kNotSeparated);
  EXPECT_EQ(combine_columns(Verdict::kHolds, Verdict::kReversed), Verdict::kNotSeparated);
  EXPECT_EQ(combine_columns(Verdict::kReversed, Verdict::kNotSeparated), Verdict::kNotSeparated);
  EXPECT_EQ(combine_columns(Verdict::kHolds, Verdict::kUntested), Verdict::kUntested);
}

TEST(Claims, PairedDifferenceUsesTheSameResamples) {
  // Per-replicate values move together: each side's own interval is wide and
  // the two overlap, but the difference is 0.5 in every resample.
  const std::vector<double> a = {1.0, 2.0, 3.0, 4.0, kNaN};
  const std::vector<double> b = {0.5, 1.5, 2.5, 3.5, kNaN};
  const PairedDifference d = paired_difference(2.5, a, 2.0, b);
  EXPECT_DOUBLE_EQ(d.value, 0.5);
  EXPECT_DOUBLE_EQ(d.ci.low, 0.5);  // the NaN resample (an empty set) is skipped
  EXPECT_DOUBLE_EQ(d.ci.high, 0.5);
  EXPECT_EQ(d.verdict, Verdict::kHolds);
  EXPECT_LT(percentile_interval(b).high, percentile_interval(a).high);
  EXPECT_GT(percentile_interval(b).high,
            percentile_interval(a).low);  // the separate intervals overlap

  // Differences 3, -1, 1, 5, 0 sorted: -1 0 1 3 5; the 2.5th and 97.5th
  // percentiles by linear interpolation: -1 + 0.1 * 1 = -0.9 and 3 + 0.9 * 2 = 4.8.
  const std::vector<double> x = {4, 1, 2, 6, 1};
  const std::vector<double> y = {1, 2, 1, 1, 1};
  const PairedDifference e = paired_difference(1.0, x, 0.0, y);
  EXPECT_NEAR(e.ci.low, -0.9, 1e-12);
  EXPECT_NEAR(e.ci.high, 4.8, 1e-12);
  EXPECT_EQ(e.verdict, Verdict::kNotSeparated);

  // No replicates: a difference without an interval.
  const PairedDifference none = paired_difference(1.0, {}, 0.0, {});
  EXPECT_DOUBLE_EQ(none.value, 1.0);
  EXPECT_TRUE(std::isnan(none.ci.low));
  EXPECT_EQ(none.verdict, Verdict::kUntested);
}

TEST(Claims, ClearWinHoldsAndItsMirrorIsReversed) {
  const PairSets sets = build_pair_sets(kMovements);
  const EvaluationResult result =
      two_metrics(all_movements(sets, Pattern::kPerfect), all_movements(sets, Pattern::kMixed));
  const ComparisonResult& a = result.metrics[0].of(Comparison::kAlignment);
  const ComparisonResult& b = result.metrics[1].of(Comparison::kAlignment);
  // A separates the sets perfectly: overlap 0 and MAP 1 (every score's n
  // nearest neighbours are of its own set).
  ASSERT_DOUBLE_EQ(a.overlap.value, 0.0);
  ASSERT_DOUBLE_EQ(a.map.value, 1.0);
  ASSERT_GT(b.overlap.value, 0.3);

  const ComparisonTest win = only_comparison(result, a_beats_b(kA, kB));
  EXPECT_DOUBLE_EQ(win.overlap.value, b.overlap.value - a.overlap.value);
  EXPECT_DOUBLE_EQ(win.map.value, a.map.value - b.map.value);
  EXPECT_GT(win.overlap.ci.low, 0.0);
  EXPECT_GT(win.map.ci.low, 0.0);
  EXPECT_EQ(win.verdict, Verdict::kHolds);

  const ComparisonTest loss = only_comparison(result, a_beats_b(kB, kA));
  EXPECT_DOUBLE_EQ(loss.overlap.value, -win.overlap.value);
  EXPECT_DOUBLE_EQ(loss.overlap.ci.low, -win.overlap.ci.high);
  EXPECT_DOUBLE_EQ(loss.map.ci.high, -win.map.ci.low);
  EXPECT_EQ(loss.verdict, Verdict::kReversed);
}

TEST(Claims, MirroredMetricsTie) {
  // A separates movements 0-2 and mixes 3-5; B the other way round, with the
  // same values: the same score sets, so the same overlap and MAP, and a
  // difference whose resampling distribution is symmetric about 0.
  const PairSets sets = build_pair_sets(kMovements);
  const auto a = raw_scores(
      sets, [](int m) { return m < 3 ? Pattern::kPerfect : Pattern::kMixed; },
      [](int m) { return m; });
  const auto b = raw_scores(
      sets, [](int m) { return m >= 3 ? Pattern::kPerfect : Pattern::kMixed; },
      [](int m) { return (m + 3) % kMovements; });
  const EvaluationResult result = two_metrics(a, b);
  const ComparisonTest tie = only_comparison(result, a_beats_b(kA, kB));
  EXPECT_EQ(tie.overlap.value, 0.0);
  EXPECT_EQ(tie.map.value, 0.0);
  EXPECT_LT(tie.overlap.ci.low, 0.0);
  EXPECT_GT(tie.overlap.ci.high, 0.0);
  EXPECT_LT(tie.map.ci.low, 0.0);
  EXPECT_GT(tie.map.ci.high, 0.0);
  EXPECT_EQ(tie.verdict, Verdict::kNotSeparated);
}

TEST(Claims, AMetricAgainstItselfIsExactlyZero) {
  const PairSets sets = build_pair_sets(kMovements);
  const auto mixed = raw_scores(
      sets, [](int m) { return m % 2 ? Pattern::kPerfect : Pattern::kMixed; },
      [](int m) { return m; });
  const EvaluationResult result = two_metrics(mixed, mixed);
  for (const Claim& claim :
       {a_beats_b(kA, kA), a_beats_b(kA, kB)}) {  // itself, and an identical copy
    const ComparisonTest same = only_comparison(result, claim);
    EXPECT_EQ(same.overlap.value, 0.0);
    EXPECT_EQ(same.overlap.ci.low, 0.0);
    EXPECT_EQ(same.overlap.ci.high, 0.0);
    EXPECT_EQ(same.map.ci.low, 0.0);
    EXPECT_EQ(same.map.ci.high, 0.0);
    EXPECT_EQ(same.verdict, Verdict::kNotSeparated);
  }
  // ... while each metric's own interval is not a point.
  EXPECT_LT(result.metrics[0].of(Comparison::kAlignment).overlap.ci.low,
            result.metrics[0].of(Comparison::kAlignment).overlap.ci.high);
}

TEST(Claims, ClaimVerdictFromItsComparisons) {
  const PairSets sets = build_pair_sets(kMovements);
  const EvaluationResult result =
      two_metrics(all_movements(sets, Pattern::kPerfect), all_movements(sets, Pattern::kMixed));
  const ClaimSide a{kA.name(), "", {kA}}, b{kB.name(), "", {kB}};
  const Claim holds_and_tie{"t1", "", Comparison::kAlignment, {{a, b}, {a, a}}};
  const Claim holds_and_reversed{"t2", "", Comparison::kAlignment, {{a, b}, {b, a}}};
  const Claim all_hold{"t3", "", Comparison::kAlignment, {{a, b}, {a, b}}};
  const std::vector<Claim> claims = {holds_and_tie, holds_and_reversed, all_hold};
  const std::vector<ClaimResult> tested = test_claims(result, claims);
  ASSERT_EQ(tested.size(), 3u);
  EXPECT_EQ(tested[0].verdict, Verdict::kNotSeparated);
  EXPECT_EQ(tested[0].holds, 1);
  EXPECT_EQ(tested[0].not_separated, 1);
  EXPECT_EQ(tested[1].verdict, Verdict::kReversed);
  EXPECT_EQ(tested[1].reversed, 1);
  EXPECT_EQ(tested[2].verdict, Verdict::kHolds);
}

TEST(Claims, MissingMetricsDropComparisonsAndNoBootstrapIsUntested) {
  const PairSets sets = build_pair_sets(kMovements);
  const EvaluationResult result =
      two_metrics(all_movements(sets, Pattern::kPerfect), all_movements(sets, Pattern::kMixed), 0);
  const Metric absent = Metric::distance(DistanceKind::kVelocity);
  const ClaimSide a{kA.name(), "", {kA}}, b{kB.name(), "", {kB}}, c{absent.name(), "", {absent}};
  const std::vector<Claim> claims = {{"partly", "", Comparison::kAlignment, {{a, b}, {a, c}}},
                                     {"none", "", Comparison::kAlignment, {{c, a}}}};
  const std::vector<ClaimResult> tested = test_claims(result, claims);
  ASSERT_EQ(tested.size(), 1u);  // "none" has nothing left to test
  EXPECT_EQ(tested[0].claim.key, "partly");
  ASSERT_EQ(tested[0].comparisons.size(), 1u);
  EXPECT_GT(tested[0].comparisons[0].overlap.value, 0.0);  // the difference is still given
  EXPECT_EQ(tested[0].comparisons[0].verdict, Verdict::kUntested);
  EXPECT_EQ(tested[0].verdict, Verdict::kUntested);
}

// An evaluation of all 15 correlation metrics, each a different mix of the
// two patterns, for mean sides and the paper's claims.
EvaluationResult fifteen_correlations(int replicates, std::uint64_t seed) {
  EvaluationResult result;
  result.sets = build_pair_sets(kMovements);
  result.movements.resize(kMovements);
  result.bootstrap = replicates;
  result.seed = seed;
  const auto counts = draw_movement_counts(kMovements, replicates, seed);
  int index = 0;
  for (const Metric& metric : Metric::all()) {
    if (!metric.is_correlation()) continue;
    const int shift = index++;
    const auto raw = raw_scores(
        result.sets,
        [=](int m) { return (m + shift) % 3 == 0 ? Pattern::kMixed : Pattern::kPerfect; },
        [=](int m) { return (m * 7 + shift) % 11; });
    result.metrics.push_back(test_metric(metric, result.sets, raw, {}, counts));
  }
  return result;
}

TEST(Claims, MeanSidesMatchTable1MeanRows) {
  const EvaluationResult result = fifteen_correlations(300, 5);
  const ClaimSide kendall = paper_claims()[2].comparisons[0].a;  // Kendall mean
  ASSERT_EQ(kendall.key, "mean-kendall");
  ASSERT_EQ(kendall.metrics.size(), 5u);
  for (bool is_map : {false, true}) {
    SideStatistic side;
    ASSERT_TRUE(side_statistic(result, kendall, Comparison::kAlignment, is_map, side));
    bool found = false;
    for (const Table1Row& row : table1_rows(result)) {
      if (row.key != "mean-kendall") continue;
      found = true;
      const StatisticWithCi& s = is_map ? row.map[0] : row.overlap[0];
      EXPECT_NEAR(side.value, s.value, 1e-15);
      const ConfidenceInterval ci = percentile_interval(side.replicates);
      EXPECT_NEAR(ci.low, s.ci.low, 1e-15);
      EXPECT_NEAR(ci.high, s.ci.high, 1e-15);
    }
    EXPECT_TRUE(found);
  }
}

TEST(Claims, DeterministicForASeedWhateverTheThreads) {
  auto run = [](int threads, std::uint64_t seed) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    return test_claims(fifteen_correlations(200, seed));
  };
  const std::vector<ClaimResult> one = run(1, 3), two = run(2, 3), other_seed = run(2, 4);
  ASSERT_EQ(one.size(), two.size());
  ASSERT_FALSE(one.empty());
  bool seed_matters = false;
  for (std::size_t c = 0; c < one.size(); ++c) {
    ASSERT_EQ(one[c].comparisons.size(), two[c].comparisons.size());
    EXPECT_EQ(one[c].verdict, two[c].verdict);
    for (std::size_t k = 0; k < one[c].comparisons.size(); ++k) {
      const ComparisonTest &x = one[c].comparisons[k], &y = two[c].comparisons[k],
                           &z = other_seed[c].comparisons[k];
      EXPECT_EQ(x.overlap.ci.low, y.overlap.ci.low);
      EXPECT_EQ(x.overlap.ci.high, y.overlap.ci.high);
      EXPECT_EQ(x.map.ci.low, y.map.ci.low);
      EXPECT_EQ(x.map.ci.high, y.map.ci.high);
      EXPECT_EQ(x.overlap.value, z.overlap.value);  // the point estimate does not resample
      if (x.map.ci.low != z.map.ci.low) seed_matters = true;
    }
  }
  EXPECT_TRUE(seed_matters);
}

TEST(Claims, PaperClaimsAreTheConclusionsStated) {
  const std::vector<Claim> claims = paper_claims();
  const std::vector<std::pair<std::string, std::size_t>> expected = {
      {"rank-beats-pearson", 10},          {"rank-beats-pearson-means", 2},
      {"kendall-best-correlation", 2},     {"displacement-kendall-best", 18},
      {"correlation-beats-distance", 1},   {"angular-beats-correlations", 15},
      {"position-beats-correlations", 15}, {"velocity-worst-alignment", 18},
      {"velocity-worst-similarity", 18}};
  ASSERT_EQ(claims.size(), expected.size());
  for (std::size_t i = 0; i < claims.size(); ++i) {
    EXPECT_EQ(claims[i].key, expected[i].first);
    EXPECT_EQ(claims[i].comparisons.size(), expected[i].second) << claims[i].key;
    EXPECT_FALSE(claims[i].statement.empty());
    for (const ClaimComparison& c : claims[i].comparisons)
      EXPECT_NE(c.a.key, c.b.key) << claims[i].key;
  }
  const bool similarity[] = {false, false, false, false, false, true, true, false, true};
  for (std::size_t i = 0; i < claims.size(); ++i) {
    EXPECT_EQ(claims[i].task, similarity[i] ? Comparison::kSimilarity : Comparison::kAlignment)
        << claims[i].key;
  }
  // Velocity is B (the side expected to lose) in all of its comparisons.
  for (const ClaimComparison& c : claims[8].comparisons) EXPECT_EQ(c.b.key, "velocity");
  EXPECT_EQ(claims[4].comparisons[0].a.metrics.size(), 15u);
  EXPECT_EQ(claims[4].comparisons[0].b.metrics.size(), 4u);
  // On the correlations alone, the claims and comparisons that need
  // distances drop out.
  const std::vector<ClaimResult> tested = test_claims(fifteen_correlations(50, 1));
  ASSERT_EQ(tested.size(), 4u);
  EXPECT_EQ(tested[0].claim.key, "rank-beats-pearson");
  EXPECT_EQ(tested[2].claim.key, "kendall-best-correlation");
  EXPECT_EQ(tested[3].claim.key, "displacement-kendall-best");
  EXPECT_EQ(tested[3].comparisons.size(), 14u);
}

}  // namespace
}  // namespace motionsim
