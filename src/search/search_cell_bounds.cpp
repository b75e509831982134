// The per-cell and per-joint kernels of the search's lower bounds: the
// angular cell bound rows of stage 5 and the per-joint best-match blocks of
// stage 4, each with a portable build and an AVX-512 one chosen at run time
// (docs/search.md, "Clip mode: the lower bounds").

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "search/search_blocks.h"
#include "search/search_bounds.h"
#include "warp/dtw_cost.h"

namespace motionsim::detail {

namespace {

constexpr double kCellBoundScale = (4.0 / std::numbers::pi) * (1.0 - kCellBoundShrink);

// The portable row: exact square roots (the compiler vectorizes the loop
// over columns for each build of target_clones).
__attribute__((target_clones("avx2", "default"))) void angular_cell_bound_row_generic(
    const double* input, const double* columns, std::size_t stride, int joints, int lo, int hi,
    double* column_min, double* sum) {
  const int count = hi - lo + 1;
  for (int k = 0; k < count; ++k) sum[k] = 0.0;
  for (int q = 0; q < joints; ++q) {
    const double a0 = input[4 * q], a1 = input[4 * q + 1], a2 = input[4 * q + 2],
                 a3 = input[4 * q + 3];
    const double* b0 = columns + (static_cast<std::size_t>(q) * 4 + 0) * stride + lo;
    const double* b1 = columns + (static_cast<std::size_t>(q) * 4 + 1) * stride + lo;
    const double* b2 = columns + (static_cast<std::size_t>(q) * 4 + 2) * stride + lo;
    const double* b3 = columns + (static_cast<std::size_t>(q) * 4 + 3) * stride + lo;
    for (int k = 0; k < count; ++k) {
      const double x = std::fabs(a0 * b0[k] + a1 * b1[k] + a2 * b2[k] + a3 * b3[k]) + kDotSlack;
      const double z = 0.5 - 0.5 * (x < 1.0 ? x : 1.0);
      sum[k] += std::sqrt(z) * (1.0 + z * (1.0 / 6.0 + z * (3.0 / 40.0)));
    }
  }
  for (int k = 0; k < count; ++k) {
    const double v = sum[k] * kCellBoundScale;
    column_min[lo + k] = column_min[lo + k] < v ? column_min[lo + k] : v;
  }
}

#if defined(__x86_64__)
// AVX-512: eight columns at a time, sqrt(z) as z * rsqrt14(z) (relative
// error below 2^-14 = 6.1e-5, inside kCellBoundShrink); z = 0 gives 0 (the
// estimate is taken of max(z, 1e-300), finite).
__attribute__((target("avx512f"))) void angular_cell_bound_row_avx512(const double* input,
                                                                      const double* columns,
                                                                      std::size_t stride,
                                                                      int joints, int lo, int hi,
                                                                      double* column_min) {
  const int count = hi - lo + 1;
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d half = _mm512_set1_pd(0.5);
  const __m512d slack = _mm512_set1_pd(kDotSlack);
  const __m512d tiny = _mm512_set1_pd(1e-300);
  const __m512d c1 = _mm512_set1_pd(1.0 / 6.0);
  const __m512d c2 = _mm512_set1_pd(3.0 / 40.0);
  const __m512d scale = _mm512_set1_pd(kCellBoundScale);
  const __m512i abs_mask = _mm512_set1_epi64(0x7fffffffffffffffLL);
  // The maskz_ forms with every lane set: the plain ones pass an undefined
  // vector that GCC 12 warns about.
  const __mmask8 all = 0xff;
  for (int k = 0; k < count; k += 8) {
    const __mmask8 mask = count - k >= 8 ? static_cast<__mmask8>(0xff)
                                         : static_cast<__mmask8>((1u << (count - k)) - 1);
    __m512d sum = _mm512_setzero_pd();
    for (int q = 0; q < joints; ++q) {
      const double* b = columns + static_cast<std::size_t>(q) * 4 * stride + lo + k;
      __m512d dot = _mm512_mul_pd(_mm512_set1_pd(input[4 * q]), _mm512_maskz_loadu_pd(mask, b));
      dot = _mm512_fmadd_pd(_mm512_set1_pd(input[4 * q + 1]),
                            _mm512_maskz_loadu_pd(mask, b + stride), dot);
      dot = _mm512_fmadd_pd(_mm512_set1_pd(input[4 * q + 2]),
                            _mm512_maskz_loadu_pd(mask, b + 2 * stride), dot);
      dot = _mm512_fmadd_pd(_mm512_set1_pd(input[4 * q + 3]),
                            _mm512_maskz_loadu_pd(mask, b + 3 * stride), dot);
      const __m512d x = _mm512_maskz_min_pd(
          all,
          _mm512_add_pd(_mm512_castsi512_pd(_mm512_and_si512(_mm512_castpd_si512(dot), abs_mask)),
                        slack),
          one);
      const __m512d z = _mm512_fnmadd_pd(half, x, half);
      const __m512d s =
          _mm512_mul_pd(z, _mm512_maskz_rsqrt14_pd(all, _mm512_maskz_max_pd(all, z, tiny)));
      const __m512d p = _mm512_fmadd_pd(z, _mm512_fmadd_pd(z, c2, c1), one);
      sum = _mm512_fmadd_pd(s, p, sum);
    }
    const __m512d v = _mm512_mul_pd(sum, scale);
    const __m512d old = _mm512_maskz_loadu_pd(mask, column_min + lo + k);
    _mm512_mask_storeu_pd(column_min + lo + k, mask, _mm512_maskz_min_pd(all, old, v));
  }
}
#endif

void joint_best_block_generic(const float* input, int joints, const float* columns,
                              std::size_t stride, int j0, int count, int r0, int r1,
                              const int* band_lo, const int* band_hi, double* best) {
  for (int q = 0; q < joints; ++q) {
    for (int l = 0; l < count; ++l) {
      const int j = j0 + l;
      float b = 0.0f;
      for (int i = r0; i <= r1; ++i) {
        if (j < band_lo[i] || j > band_hi[i]) continue;
        const float* p = input + (static_cast<std::size_t>(i) * joints + q) * 4;
        const float* r = columns + static_cast<std::size_t>(q) * 4 * stride + j;
        const float dot =
            std::fabs(p[0] * r[0] + p[1] * r[stride] + p[2] * r[2 * stride] + p[3] * r[3 * stride]);
        b = b > dot ? b : dot;
      }
      best[q * kJointBlock + l] = b;
    }
  }
}

#if defined(__x86_64__)
__attribute__((target("avx512f"))) void joint_best_block_avx512(
    const float* input, int joints, const float* columns, std::size_t stride, int j0, int count,
    int r0, int r1, const int* band_lo, const int* band_hi, double* best) {
  thread_local std::vector<__mmask16> masks;
  masks.resize(static_cast<std::size_t>(r1 - r0 + 1));
  for (int i = r0; i <= r1; ++i)
    masks[i - r0] = static_cast<__mmask16>(block_mask(j0, count, band_lo[i], band_hi[i]));
  const __m512i abs_mask = _mm512_set1_epi32(0x7fffffff);
  for (int q = 0; q < joints; ++q) {
    __m512 b[4];
    load_block_columns(columns + static_cast<std::size_t>(q) * 4 * stride + j0, stride, count, b);
    const __m512 b0 = b[0], b1 = b[1], b2 = b[2], b3 = b[3];
    __m512 acc = _mm512_setzero_ps();
    const float* p = input + (static_cast<std::size_t>(r0) * joints + q) * 4;
    const std::size_t step = static_cast<std::size_t>(joints) * 4;
    for (int i = r0; i <= r1; ++i, p += step) {
      __m512 dot = _mm512_mul_ps(_mm512_set1_ps(p[0]), b0);
      dot = _mm512_fmadd_ps(_mm512_set1_ps(p[1]), b1, dot);
      dot = _mm512_fmadd_ps(_mm512_set1_ps(p[2]), b2, dot);
      dot = _mm512_fmadd_ps(_mm512_set1_ps(p[3]), b3, dot);
      const __m512 a = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(dot), abs_mask));
      acc = _mm512_mask_max_ps(acc, masks[i - r0], acc, a);
    }
    alignas(64) float lanes[kJointBlock];
    _mm512_store_ps(lanes, acc);
    for (int l = 0; l < kJointBlock; ++l) best[q * kJointBlock + l] = lanes[l];
  }
}
#endif

// The serial chain: one add and one min per cell, each waiting for the last.
void take_band_row_generic(int i, int lo, int hi, const double* cells, const double* column_bound,
                           double* column_min, double* path) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int j = lo; j <= hi; ++j) {
    const double cell = cells[j - lo];
    column_min[j] = std::min(column_min[j], cell);
    const double before_j = j == 0 ? (i == 0 ? 0.0 : inf) : path[j - 1];
    path[j] = std::min(path[j], std::max(cell, column_bound[j]) + before_j);
  }
}

#if defined(__x86_64__)
// Lanes shifted up by S (lane l takes lane l - S), the low S lanes from `fill`.
template <int S>
__attribute__((target("avx512f"))) inline __m512d shift_up(__m512d v, __m512d fill) {
  return _mm512_castsi512_pd(
      _mm512_maskz_alignr_epi64(0xff, _mm512_castpd_si512(v), _mm512_castpd_si512(fill), 8 - S));
}

// One step of the (min, +) scan: lane l's map y -> min(a_l, b_l + y)
// composed after lane (l - S)'s; the lanes below S compose with the
// identity (a = inf, b = 0).
template <int S>
__attribute__((target("avx512f"))) inline void scan_step(__m512d& a, __m512d& b, __m512d inf,
                                                         __m512d zero) {
  a = _mm512_maskz_min_pd(0xff, a, _mm512_add_pd(b, shift_up<S>(a, inf)));
  b = _mm512_add_pd(b, shift_up<S>(b, zero));
}

// Eight columns at a time: with b_j = max(cell, column_bound[j]) and a_j =
// the old path[j], path[j] = min(a_j, b_j + path[j - 1]) is the map y ->
// min(a_j, b_j + y) applied to path[j - 1]; maps of this form compose to
// one of the same form ((a2, b2) after (a1, b1) = (min(a2, b2 + a1), b2 +
// b1)), so three shift-and-combine steps give every lane the composition
// of the lanes below it, independent of the carry, and the carry (the last
// path value so far) costs one add and one min per eight columns. Only
// adds of non-negative terms and mins: each value is a min of sums of the
// same terms as the chain's, associated differently.
__attribute__((target("avx512f"))) void take_band_row_avx512(int i, int lo, int hi,
                                                             const double* cells,
                                                             const double* column_bound,
                                                             double* column_min, double* path) {
  const int count = hi - lo + 1;
  const __m512d inf = _mm512_set1_pd(std::numeric_limits<double>::infinity());
  const __m512d zero = _mm512_setzero_pd();
  const __m512i last_lane = _mm512_set1_epi64(7);
  const double first =
      lo == 0 ? (i == 0 ? 0.0 : std::numeric_limits<double>::infinity()) : path[lo - 1];
  __m512d carry = _mm512_set1_pd(first);
  for (int k = 0; k < count; k += 8) {
    const __mmask8 mask = count - k >= 8 ? static_cast<__mmask8>(0xff)
                                         : static_cast<__mmask8>((1u << (count - k)) - 1);
    const int j = lo + k;
    // Lanes past hi: cell and bound 0, old path inf; they sit above the
    // valid lanes, which the scan never reads from.
    const __m512d cell = _mm512_maskz_loadu_pd(mask, cells + k);
    const __m512d old_min = _mm512_mask_loadu_pd(inf, mask, column_min + j);
    _mm512_mask_storeu_pd(column_min + j, mask, _mm512_maskz_min_pd(0xff, old_min, cell));
    __m512d b = _mm512_maskz_max_pd(0xff, cell, _mm512_maskz_loadu_pd(mask, column_bound + j));
    __m512d a = _mm512_mask_loadu_pd(inf, mask, path + j);
    scan_step<1>(a, b, inf, zero);
    scan_step<2>(a, b, inf, zero);
    scan_step<4>(a, b, inf, zero);
    const __m512d y = _mm512_maskz_min_pd(0xff, a, _mm512_add_pd(b, carry));
    _mm512_mask_storeu_pd(path + j, mask, y);
    carry = _mm512_maskz_permutexvar_pd(0xff, last_lane, y);
  }
}
#endif

}  // namespace

void joint_best_block(const float* input, int joints, const float* columns, std::size_t stride,
                      int j0, int count, int r0, int r1, const int* band_lo, const int* band_hi,
                      double* best) {
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512)
    return joint_best_block_avx512(input, joints, columns, stride, j0, count, r0, r1, band_lo,
                                   band_hi, best);
#endif
  joint_best_block_generic(input, joints, columns, stride, j0, count, r0, r1, band_lo, band_hi,
                           best);
}

void joint_best_block_portable(const float* input, int joints, const float* columns,
                               std::size_t stride, int j0, int count, int r0, int r1,
                               const int* band_lo, const int* band_hi, double* best) {
  joint_best_block_generic(input, joints, columns, stride, j0, count, r0, r1, band_lo, band_hi,
                           best);
}

double angle_lower_bound(double abs_dot) {
  const double x = std::min(1.0, abs_dot + kDotSlack);
  const double z = 0.5 - 0.5 * x;
  return std::sqrt(z) * (1.0 + z * (1.0 / 6.0 + z * (3.0 / 40.0))) * kCellBoundScale;
}

void angular_cell_bound_row(const double* input, const double* columns, std::size_t stride,
                            int joints, int lo, int hi, double* column_min) {
  if (hi < lo) return;
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512)
    return angular_cell_bound_row_avx512(input, columns, stride, joints, lo, hi, column_min);
#endif
  angular_cell_bound_row_portable(input, columns, stride, joints, lo, hi, column_min);
}

void angular_cell_bound_row_portable(const double* input, const double* columns, std::size_t stride,
                                     int joints, int lo, int hi, double* column_min) {
  if (hi < lo) return;
  thread_local std::vector<double> sum;
  sum.resize(static_cast<std::size_t>(hi - lo + 1));
  angular_cell_bound_row_generic(input, columns, stride, joints, lo, hi, column_min, sum.data());
}

}  // namespace motionsim::detail

namespace motionsim::detail {

void take_band_row(int i, int lo, int hi, const double* cells, const double* column_bound,
                   double* column_min, double* path) {
  if (hi < lo) return;
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return take_band_row_avx512(i, lo, hi, cells, column_bound, column_min, path);
#endif
  take_band_row_generic(i, lo, hi, cells, column_bound, column_min, path);
}

void take_band_row_portable(int i, int lo, int hi, const double* cells, const double* column_bound,
                            double* column_min, double* path) {
  take_band_row_generic(i, lo, hi, cells, column_bound, column_min, path);
}

}  // namespace motionsim::detail
