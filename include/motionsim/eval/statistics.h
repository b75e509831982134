#pragma once
// The statistics of section 4.6 of the paper: the overlap test (Mann-Whitney
// U, eq. 8), the mean average precision test (eqs. 9 and 10), and the
// normality tests the paper cites for choosing a non-parametric test
// (Shapiro-Wilk, D'Agostino skew, Anscombe-Glynn kurtosis).
//
// Every score may carry an integer weight (its multiplicity): the bootstrap
// resamples movements, and a movement drawn twice contributes each of its
// scores twice. A weight of 0 removes the score. With all weights 1 the
// functions compute the plain statistics.

#include <cstdint>
#include <span>
#include <vector>

namespace motionsim {

// Standard normal distribution.
double normal_cdf(double x);
double normal_sf(double x);  // 1 - cdf, accurate in the upper tail
// Inverse of normal_cdf for p in (0, 1); NaN outside.
double normal_quantile(double p);

// Overlap test: with U = #{(a, b): a < b} + #{(a, b): a == b} / 2 over all
// pairs of a score a of set A and b of set B (weights multiply),
// returns min(U, na nb - U) / (na nb). This is eq. 8's p, "the probability
// that a score from the set with the higher mean falls below one from the
// other set", folded into [0, 0.5] so it does not depend on which set is
// called A nor on whether higher or lower scores mean "more similar".
// NaN when a set is empty.
double overlap_probability(std::span<const double> a, std::span<const double> b);
// Scores pooled and sorted: `values` ascending, `in_a` the set of each,
// `weights` their multiplicities. Linear time.
double overlap_probability_sorted(std::span<const double> values,
                                  std::span<const std::uint8_t> in_a, std::span<const int> weights);

// MAP test over the pooled scores of two sets. For each query score q, all
// OTHER scores are ranked by |s - q|, walking outward from q's position in
// the ascending pool: the query's own extra copies (weight > 1) come first
// (distance 0); on equal distance a score below q's position comes before
// one above it, and of equal scores on one side the one nearer q's position
// in the pool comes first. With n = the number of other scores of
// q's set, AP(q) = sum_{k=1..n} P_k rel_k / n (eq. 9: the sum stops at rank
// n, so AP = 1 exactly when q's n nearest neighbours are all from its own
// set), and MAP = mean AP over all Q scores (eq. 10). A set of a single score
// has n = 0 and AP 0. O(Q^2) time, O(Q) memory. NaN when both sets are empty.
double mean_average_precision(std::span<const double> a, std::span<const double> b);
// As above on a pool sorted ascending (ties in input order), with weights.
double mean_average_precision_sorted(std::span<const double> values,
                                     std::span<const std::uint8_t> in_a,
                                     std::span<const int> weights);

// Sorts a pooled copy of a and b ascending, stable (a's scores before b's on
// equal values, each set in its order), for the *_sorted functions.
struct SortedPool {
  std::vector<double> values;
  std::vector<std::uint8_t> in_a;
  // Position in the pool of a[i] is position_of[i]; of b[j], position_of[na + j].
  std::vector<int> position_of;
};
SortedPool sort_pool(std::span<const double> a, std::span<const double> b);

// Normality tests. `statistic` is W for Shapiro-Wilk and the z score for the
// D'Agostino tests; `p_value` the two-sided (for z) p value. `valid` is false
// (and both NaN) when the sample is too small (Shapiro-Wilk: n < 3 or
// n > 5000; skew: n < 8; kurtosis: n < 5) or has zero range.
struct NormalityResult {
  bool valid = false;
  double statistic = 0.0;
  double p_value = 0.0;
  bool passes(double alpha = 0.05) const { return valid && p_value >= alpha; }
};
// Royston (1995), algorithm AS R94: W and its p value.
NormalityResult shapiro_wilk(std::span<const double> sample);
// D'Agostino (1970) test of skewness, as in D'Agostino, Belanger and
// D'Agostino (1990).
NormalityResult dagostino_skew(std::span<const double> sample);
// Anscombe and Glynn (1983) test of kurtosis.
NormalityResult dagostino_kurtosis(std::span<const double> sample);

double mean(std::span<const double> values);

// The percentile of `sorted` (ascending) at fraction q in [0, 1], linear
// interpolation between closest ranks (numpy's default "linear").
double percentile_sorted(std::span<const double> sorted, double q);

}  // namespace motionsim
