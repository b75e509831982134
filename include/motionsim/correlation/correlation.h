#pragma once
// Pearson, Spearman and Kendall tau-b correlation of two equal-length series,
// and the per-series scoring rule of section 4.5 of the paper.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace motionsim {

enum class CorrelationMethod : unsigned char { kPearson, kSpearman, kKendall };

inline constexpr CorrelationMethod kAllCorrelationMethods[] = {
    CorrelationMethod::kPearson, CorrelationMethod::kSpearman, CorrelationMethod::kKendall};

// "pearson", "spearman", "kendall".
std::string_view correlation_method_name(CorrelationMethod method);

// A series pair whose range (max - min) is below this in both clips scores 1.
inline constexpr double kFlatSeriesRange = 1e-5;

// Scratch space reused across calls so the hot loop allocates at most once.
struct CorrelationWorkspace {
  std::vector<double> buffer_a, buffer_b;
  std::vector<int> order, scratch;
  std::vector<int> order_b, ranks, runs;  // Kendall: b's order, b's ranks in a's order, run starts
};

// Plain coefficients. Return NaN when a series has zero variance.
double pearson(std::span<const double> a, std::span<const double> b);
// Pearson of average ranks (ties get the mean of the ranks they span).
double spearman(std::span<const double> a, std::span<const double> b,
                CorrelationWorkspace& workspace);
// Kendall tau-b with ties, O(n log n) (Knight 1966).
double kendall_tau_b(std::span<const double> a, std::span<const double> b,
                     CorrelationWorkspace& workspace);
// The O(n^2) definition, for differential tests.
double kendall_tau_b_naive(std::span<const double> a, std::span<const double> b);

double correlate(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                 CorrelationWorkspace& workspace);

// Row by row: out[r] = correlate(method, row r of a, row r of b) for
// out.size() rows of `columns` samples each, stored row-major (a[r * columns
// + c]). A row holding a NaN gives NaN, as do rows of zero variance and rows
// of fewer than two samples. Throws Error(kInvalidArgument) unless a and b both hold
// out.size() * columns values. One workspace for all rows.
void correlate_rows(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                    std::size_t columns, std::span<double> out);

// The score of one joint-axis series pair: 1 when both series are flat
// (range < kFlatSeriesRange); 0 when only one is (correlation undefined, the
// series do not move together); the coefficient otherwise.
double series_score(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                    CorrelationWorkspace& workspace);

// series_score of Spearman and of Kendall on one series pair at once, equal
// to the two calls bit for bit: each series is range-checked and sorted
// once, and Kendall's ranks of b in a's order come from b's own order
// (counting, no second sort of b).
struct RankScores {
  double spearman = 0.0;
  double kendall = 0.0;
};
RankScores rank_series_scores(std::span<const double> a, std::span<const double> b,
                              CorrelationWorkspace& workspace);

// What the scoring rule needs from one series that does not depend on the
// series it is compared with: its range (the flat test) and, for Spearman
// and Kendall, its sorted order. A clip scored in many pairs ranks each of
// its series once (see metrics/scoring_clip.h).
struct RankedSeries {
  double min = 0.0;
  double max = 0.0;
  bool has_nan = false;
  bool may_have_ties = false;  // false: no two samples are equal
  std::vector<int> order;      // sample indices by (value, index); empty when not computed
  // What Kendall reads of the series it ranks in the other one's order
  // (the second of a pair), kept for a series ranked in many pairs: per
  // sample, the sorted position of the first sample equal to it (its own
  // position when it has no equal), and the number of tied pairs. Empty
  // (and 0) when not computed; Kendall then counts them itself.
  std::vector<int> run_start;
  std::int64_t tied_pairs = 0;
};
// The range always; the order when `with_order` and a rank score can need
// it (not for a flat series or one holding a NaN, which no rank score sorts),
// and with it the runs when `with_runs`.
RankedSeries rank_series(std::span<const double> values, bool with_order, bool with_runs = false);

// series_score and rank_series_scores with each series' RankedSeries given
// (rank_series of that very series): equal to them bit for bit, without
// their range passes and sorts. Throws Error(kInvalidArgument) when an order a rank
// score needs was not computed or a RankedSeries does not fit its series.
double series_score(CorrelationMethod method, std::span<const double> a, std::span<const double> b,
                    const RankedSeries& ranked_a, const RankedSeries& ranked_b,
                    CorrelationWorkspace& workspace);
RankScores rank_series_scores(std::span<const double> a, std::span<const double> b,
                              const RankedSeries& ranked_a, const RankedSeries& ranked_b,
                              CorrelationWorkspace& workspace);

}  // namespace motionsim
