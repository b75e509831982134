#include "motionsim/eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "eval/map_walk_step.h"

namespace motionsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// c[0] + c[1] x + c[2] x^2 + ... (Horner).
double poly(std::span<const double> c, double x) {
  double result = 0.0;
  for (std::size_t i = c.size(); i-- > 0;) result = result * x + c[i];
  return result;
}

NormalityResult invalid_result() { return {false, kNaN, kNaN}; }

// Central moments m2, m3, m4 (biased, divided by n).
struct Moments {
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
};
Moments central_moments(std::span<const double> x) {
  const double mu = mean(x);
  Moments m;
  for (double v : x) {
    const double d = v - mu;
    const double d2 = d * d;
    m.m2 += d2;
    m.m3 += d2 * d;
    m.m4 += d2 * d2;
  }
  const double n = static_cast<double>(x.size());
  m.m2 /= n;
  m.m3 /= n;
  m.m4 /= n;
  return m;
}

bool has_spread(std::span<const double> x) {
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return std::isfinite(*lo) && std::isfinite(*hi) && *hi > *lo;
}

}  // namespace

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }
double normal_sf(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) return kNaN;
  // Acklam's rational approximation (relative error < 1.15e-9), then one
  // Halley step on erfc, which brings it to full double precision.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x = 0.0;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - kLow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // Halley refinement; the error is measured in the tail that keeps precision.
  const double e = x < 0.0 ? normal_cdf(x) - p : (1.0 - p) - normal_sf(x);
  const double u = e * std::sqrt(2.0 * kPi) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

double mean(std::span<const double> values) {
  if (values.empty()) return kNaN;
  // Plain summation in index order: deterministic.
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double percentile_sorted(std::span<const double> sorted, double q) {
  if (sorted.empty() || !(q >= 0.0 && q <= 1.0)) return kNaN;
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

SortedPool sort_pool(std::span<const double> a, std::span<const double> b) {
  const std::size_t total = a.size() + b.size();
  std::vector<int> order(total);
  std::iota(order.begin(), order.end(), 0);
  auto value = [&](int i) {
    return static_cast<std::size_t>(i) < a.size() ? a[i] : b[i - a.size()];
  };
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return value(x) < value(y); });
  SortedPool pool;
  pool.values.resize(total);
  pool.in_a.resize(total);
  pool.position_of.resize(total);
  for (std::size_t k = 0; k < total; ++k) {
    const int i = order[k];
    pool.values[k] = value(i);
    pool.in_a[k] = static_cast<std::size_t>(i) < a.size() ? 1 : 0;
    pool.position_of[i] = static_cast<int>(k);
  }
  return pool;
}

double overlap_probability_sorted(std::span<const double> values,
                                  std::span<const std::uint8_t> in_a,
                                  std::span<const int> weights) {
  double total_a = 0.0, total_b = 0.0, u = 0.0, b_below = 0.0;
  std::size_t k = 0;
  while (k < values.size()) {
    // One group of equal values: b scores in it count half.
    double group_a = 0.0, group_b = 0.0;
    std::size_t end = k;
    while (end < values.size() && values[end] == values[k]) {
      (in_a[end] ? group_a : group_b) += weights[end];
      ++end;
    }
    // U counts pairs with a < b, so a's scores look up the b scores above them:
    // accumulate (b above) as (total b - b below - b in the group / 2) later.
    u += group_a * (b_below + 0.5 * group_b);
    b_below += group_b;
    total_a += group_a;
    total_b += group_b;
    k = end;
  }
  if (total_a <= 0.0 || total_b <= 0.0) return kNaN;
  // u counts pairs with b < a (plus half ties); its complement counts a < b.
  // The fold makes the direction irrelevant.
  const double pairs = total_a * total_b;
  return std::min(u, pairs - u) / pairs;
}

double overlap_probability(std::span<const double> a, std::span<const double> b) {
  const SortedPool pool = sort_pool(a, b);
  const std::vector<int> ones(pool.values.size(), 1);
  return overlap_probability_sorted(pool.values, pool.in_a, ones);
}

double mean_average_precision_sorted(std::span<const double> all_values,
                                     std::span<const std::uint8_t> all_in_a,
                                     std::span<const int> all_weights) {
  // Drop weight-0 scores once so the walks below only see present ones.
  std::vector<double> values;
  std::vector<std::uint8_t> in_a;
  std::vector<int> weights;
  values.reserve(all_values.size());
  in_a.reserve(all_values.size());
  weights.reserve(all_values.size());
  long long set_total[2] = {0, 0};
  for (std::size_t k = 0; k < all_values.size(); ++k) {
    if (all_weights[k] <= 0) continue;
    values.push_back(all_values[k]);
    in_a.push_back(all_in_a[k]);
    weights.push_back(all_weights[k]);
    set_total[all_in_a[k] ? 1 : 0] += all_weights[k];
  }
  const long long q_total = set_total[0] + set_total[1];
  if (q_total == 0) return kNaN;
  const long long size = static_cast<long long>(values.size());

  // Harmonic numbers for PrecisionSum.
  std::vector<double> harmonic(static_cast<std::size_t>(q_total) + 1, 0.0);
  for (long long k = 1; k <= q_total; ++k)
    harmonic[k] = harmonic[k - 1] + 1.0 / static_cast<double>(k);
  // Prefix sums of weights, and the runs of consecutive scores of one set.
  std::vector<long long> prefix(static_cast<std::size_t>(size) + 1, 0);
  for (long long k = 0; k < size; ++k) prefix[k + 1] = prefix[k] + weights[k];
  std::vector<long long> run_begin(static_cast<std::size_t>(size)),
      run_end(static_cast<std::size_t>(size));
  for (long long k = 0; k < size; ++k)
    run_begin[k] = (k > 0 && in_a[k - 1] == in_a[k]) ? run_begin[k - 1] : k;
  for (long long k = size; k-- > 0;)
    run_end[k] = (k + 1 < size && in_a[k + 1] == in_a[k]) ? run_end[k + 1] : k + 1;

  double ap_sum = 0.0;
  for (long long p = 0; p < size; ++p) {
    const int own_set = in_a[p];
    const long long n = set_total[own_set] - 1;  // other scores of q's set
    if (n <= 0) continue;                        // AP 0
    detail::PrecisionSum precision{n, harmonic};
    precision.take(weights[p] - 1, true);  // the query's own copies, distance 0
    // Walk outward block by block (detail::next_walk_block).
    std::int64_t left = p - 1, right = p + 1;
    while (precision.rank < n && (left >= 0 || right < size)) {
      const std::int64_t old_left = left, old_right = right;
      const int set =
          detail::next_walk_block<long long>(values, in_a, run_begin, run_end, p, left, right);
      precision.take(prefix[old_left + 1] - prefix[left + 1] + prefix[right] - prefix[old_right],
                     set == own_set);
    }
    ap_sum += weights[p] * (precision.sum / static_cast<double>(n));
  }
  return ap_sum / static_cast<double>(q_total);
}

double mean_average_precision(std::span<const double> a, std::span<const double> b) {
  const SortedPool pool = sort_pool(a, b);
  const std::vector<int> ones(pool.values.size(), 1);
  return mean_average_precision_sorted(pool.values, pool.in_a, ones);
}

NormalityResult shapiro_wilk(std::span<const double> sample) {
  const int n = static_cast<int>(sample.size());
  if (n < 3 || n > 5000 || !has_spread(sample)) return invalid_result();
  std::vector<double> x(sample.begin(), sample.end());
  std::sort(x.begin(), x.end());
  const int half = n / 2;

  // Coefficients a_1..a_half (Royston 1992/1995, AS R94).
  std::vector<double> a(static_cast<std::size_t>(half));
  if (n == 3) {
    a[0] = std::sqrt(0.5);
  } else {
    static constexpr double c1[] = {0.0, 0.221157, -0.147981, -2.07119, 4.434685, -2.706056};
    static constexpr double c2[] = {0.0, 0.042981, -0.293762, -1.752461, 5.682633, -3.582633};
    std::vector<double> m(static_cast<std::size_t>(half));
    double summ2 = 0.0;
    for (int i = 0; i < half; ++i) {
      m[i] = normal_quantile((i + 1 - 0.375) / (n + 0.25));
      summ2 += m[i] * m[i];
    }
    summ2 *= 2.0;
    const double ssumm2 = std::sqrt(summ2);
    const double rsn = 1.0 / std::sqrt(static_cast<double>(n));
    const double a1 = poly(c1, rsn) - m[0] / ssumm2;
    int first_plain = 1;
    double fac = 0.0;
    if (n > 5) {
      first_plain = 2;
      const double a2 = -m[1] / ssumm2 + poly(c2, rsn);
      fac = std::sqrt((summ2 - 2.0 * m[0] * m[0] - 2.0 * m[1] * m[1]) /
                      (1.0 - 2.0 * a1 * a1 - 2.0 * a2 * a2));
      a[1] = a2;
    } else {
      fac = std::sqrt((summ2 - 2.0 * m[0] * m[0]) / (1.0 - 2.0 * a1 * a1));
    }
    a[0] = a1;
    for (int i = first_plain; i < half; ++i) a[i] = -m[i] / fac;
  }

  const double mu = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - mu) * (v - mu);
  double numerator = 0.0;
  for (int i = 0; i < half; ++i) numerator += a[i] * (x[n - 1 - i] - x[i]);
  double w = numerator * numerator / ss;
  w = std::min(w, 1.0);

  NormalityResult result{true, w, 0.0};
  if (n == 3) {
    // Exact distribution for n = 3.
    result.p_value = std::max(0.0, 6.0 / kPi * (std::asin(std::sqrt(w)) - kPi / 3.0));
    return result;
  }
  const double y = std::log(1.0 - w);
  const double xx = std::log(static_cast<double>(n));
  double mu_z = 0.0, sigma_z = 0.0, z = 0.0;
  if (n <= 11) {
    static constexpr double g[] = {-2.273, 0.459};
    static constexpr double c3[] = {0.544, -0.39978, 0.025054, -6.714e-4};
    static constexpr double c4[] = {1.3822, -0.77857, 0.062767, -0.0020322};
    const double gamma = poly(g, n);
    if (y >= gamma) {
      result.p_value = 1e-99;  // beyond the approximation: as AS R94
      return result;
    }
    z = -std::log(gamma - y);
    mu_z = poly(c3, n);
    sigma_z = std::exp(poly(c4, n));
  } else {
    static constexpr double c5[] = {-1.5861, -0.31082, -0.083751, 0.0038915};
    static constexpr double c6[] = {-0.4803, -0.082676, 0.0030302};
    z = y;
    mu_z = poly(c5, xx);
    sigma_z = std::exp(poly(c6, xx));
  }
  result.p_value = normal_sf((z - mu_z) / sigma_z);
  return result;
}

NormalityResult dagostino_skew(std::span<const double> sample) {
  const double n = static_cast<double>(sample.size());
  if (sample.size() < 8 || !has_spread(sample)) return invalid_result();
  const Moments m = central_moments(sample);
  const double b1 = m.m3 / std::pow(m.m2, 1.5);
  const double y = b1 * std::sqrt((n + 1.0) * (n + 3.0) / (6.0 * (n - 2.0)));
  const double beta2 = 3.0 * (n * n + 27.0 * n - 70.0) * (n + 1.0) * (n + 3.0) /
                       ((n - 2.0) * (n + 5.0) * (n + 7.0) * (n + 9.0));
  const double w2 = -1.0 + std::sqrt(2.0 * (beta2 - 1.0));
  const double delta = 1.0 / std::sqrt(0.5 * std::log(w2));
  const double alpha = std::sqrt(2.0 / (w2 - 1.0));
  const double ya = y / alpha;
  const double z = delta * std::log(ya + std::sqrt(ya * ya + 1.0));  // delta * asinh(y / alpha)
  return {true, z, 2.0 * normal_sf(std::abs(z))};
}

NormalityResult dagostino_kurtosis(std::span<const double> sample) {
  const double n = static_cast<double>(sample.size());
  if (sample.size() < 5 || !has_spread(sample)) return invalid_result();
  const Moments m = central_moments(sample);
  const double b2 = m.m4 / (m.m2 * m.m2);
  const double expected = 3.0 * (n - 1.0) / (n + 1.0);
  const double variance =
      24.0 * n * (n - 2.0) * (n - 3.0) / ((n + 1.0) * (n + 1.0) * (n + 3.0) * (n + 5.0));
  const double x = (b2 - expected) / std::sqrt(variance);
  const double sqrt_beta1 = 6.0 * (n * n - 5.0 * n + 2.0) / ((n + 7.0) * (n + 9.0)) *
                            std::sqrt(6.0 * (n + 3.0) * (n + 5.0) / (n * (n - 2.0) * (n - 3.0)));
  const double big_a =
      6.0 +
      8.0 / sqrt_beta1 * (2.0 / sqrt_beta1 + std::sqrt(1.0 + 4.0 / (sqrt_beta1 * sqrt_beta1)));
  const double term1 = 1.0 - 2.0 / (9.0 * big_a);
  const double denom = 1.0 + x * std::sqrt(2.0 / (big_a - 4.0));
  if (denom == 0.0) return invalid_result();
  const double term2 = std::copysign(std::cbrt((1.0 - 2.0 / big_a) / std::abs(denom)), denom);
  const double z = (term1 - term2) / std::sqrt(2.0 / (9.0 * big_a));
  return {true, z, 2.0 * normal_sf(std::abs(z))};
}

}  // namespace motionsim
