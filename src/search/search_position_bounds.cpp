// The per-joint kernel of stage 4 for positions (docs/search.md, "Clip mode:
// the lower bounds", and "Floating point"): per joint, the least squared
// distance between a query frame and the library frames of its window, a
// block of kJointBlock query columns at a time from float copies of both
// sides; a portable build (double arithmetic) and an AVX-512 one (single
// precision, 16 lanes) chosen at run time.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "search/search_blocks.h"
#include "search/search_bounds.h"

namespace motionsim::detail {

namespace {

// Double arithmetic on the float values (exact conversions): its rounding
// is far inside the single-precision margin position_joint_lower_bound
// takes. Each row updates the contiguous lanes its band covers, a loop the
// compiler vectorizes (AVX2 clone: four lanes).
__attribute__((target_clones("avx2", "default"))) void position_best_block_generic(
    const float* input, int joints, const float* columns, std::size_t stride, int j0, int count,
    int r0, int r1, const int* band_lo, const int* band_hi, double* best) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int q = 0; q < joints; ++q) {
    const float* r = columns + static_cast<std::size_t>(q) * 3 * stride + j0;
    double y0[kJointBlock], y1[kJointBlock], y2[kJointBlock], b[kJointBlock];
    for (int l = 0; l < kJointBlock; ++l) {
      y0[l] = r[l];
      y1[l] = r[stride + l];
      y2[l] = r[2 * stride + l];
      b[l] = inf;
    }
    const float* p = input + (static_cast<std::size_t>(r0) * joints + q) * 3;
    const std::size_t step = static_cast<std::size_t>(joints) * 3;
    for (int i = r0; i <= r1; ++i, p += step) {
      const int first = std::max(0, band_lo[i] - j0);
      const int last = std::min(count - 1, band_hi[i] - j0);
      const double x0 = p[0], x1 = p[1], x2 = p[2];
      for (int l = first; l <= last; ++l) {
        const double dx = x0 - y0[l], dy = x1 - y1[l], dz = x2 - y2[l];
        const double d2 = dx * dx + dy * dy + dz * dz;
        b[l] = b[l] < d2 ? b[l] : d2;
      }
    }
    for (int l = 0; l < kJointBlock; ++l) best[q * kJointBlock + l] = l < count ? b[l] : inf;
  }
}

#if defined(__x86_64__)
// The float squared distance from library point x to the 16 query points (b0, b1, b2).
__attribute__((target("avx512f"))) inline __m512 squared_distance(const float* x, __m512 b0,
                                                                  __m512 b1, __m512 b2) {
  const __m512 dx = _mm512_sub_ps(_mm512_set1_ps(x[0]), b0);
  const __m512 dy = _mm512_sub_ps(_mm512_set1_ps(x[1]), b1);
  const __m512 dz = _mm512_sub_ps(_mm512_set1_ps(x[2]), b2);
  const __m512 d2 = _mm512_mul_ps(dx, dx);
  return _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, d2));
}

// The query's 16 columns of one joint stay in registers; each library row
// is three broadcasts, three subtractions, a multiply, two FMAs and a masked
// min (the band as the row's lane mask).
__attribute__((target("avx512f"))) void position_best_block_avx512(
    const float* input, int joints, const float* columns, std::size_t stride, int j0, int count,
    int r0, int r1, const int* band_lo, const int* band_hi, double* best) {
  thread_local std::vector<__mmask16> masks;
  masks.resize(static_cast<std::size_t>(r1 - r0 + 1));
  for (int i = r0; i <= r1; ++i)
    masks[i - r0] = static_cast<__mmask16>(block_mask(j0, count, band_lo[i], band_hi[i]));
  const __m512 inf = _mm512_set1_ps(std::numeric_limits<float>::infinity());
  const std::size_t step = static_cast<std::size_t>(joints) * 3;
  for (int q = 0; q < joints; ++q) {
    __m512 b[3];
    load_block_columns(columns + static_cast<std::size_t>(q) * 3 * stride + j0, stride, count, b);
    const __m512 b0 = b[0], b1 = b[1], b2 = b[2];
    // Two accumulators (even and odd rows): one min chain would wait on the
    // min's latency each row. min is exact, so the result is the same.
    __m512 acc = inf;
    __m512 acc_odd = inf;
    const float* p = input + (static_cast<std::size_t>(r0) * joints + q) * 3;
    int i = r0;
    for (; i + 1 <= r1; i += 2, p += 2 * step) {
      acc = _mm512_mask_min_ps(acc, masks[i - r0], acc, squared_distance(p, b0, b1, b2));
      acc_odd = _mm512_mask_min_ps(acc_odd, masks[i + 1 - r0], acc_odd,
                                   squared_distance(p + step, b0, b1, b2));
    }
    if (i <= r1) acc = _mm512_mask_min_ps(acc, masks[i - r0], acc, squared_distance(p, b0, b1, b2));
    acc = _mm512_maskz_min_ps(0xffff, acc, acc_odd);
    alignas(64) float lanes[kJointBlock];
    _mm512_store_ps(lanes, acc);
    for (int l = 0; l < kJointBlock; ++l) best[q * kJointBlock + l] = lanes[l];
  }
}

// Eight columns at a time: the square roots correctly rounded (vsqrtpd).
__attribute__((target("avx512f"))) void position_block_bounds_avx512(const double* best, int joints,
                                                                     double margin, double* sums) {
  const __m512d shrink = _mm512_set1_pd(kFloatSquareShrink);
  const __m512d lowered = _mm512_set1_pd(margin);
  const __m512d zero = _mm512_setzero_pd();
  __m512d lo = zero;
  __m512d hi = zero;
  const __mmask8 all = 0xff;
  for (int q = 0; q < joints; ++q) {
    const double* b = best + static_cast<std::size_t>(q) * kJointBlock;
    const __m512d d0 = _mm512_sub_pd(
        _mm512_maskz_sqrt_pd(all, _mm512_mul_pd(_mm512_loadu_pd(b), shrink)), lowered);
    const __m512d d1 = _mm512_sub_pd(
        _mm512_maskz_sqrt_pd(all, _mm512_mul_pd(_mm512_loadu_pd(b + 8), shrink)), lowered);
    lo = _mm512_add_pd(lo, _mm512_maskz_max_pd(all, d0, zero));
    hi = _mm512_add_pd(hi, _mm512_maskz_max_pd(all, d1, zero));
  }
  _mm512_storeu_pd(sums, lo);
  _mm512_storeu_pd(sums + 8, hi);
}
#endif

#if defined(__x86_64__)
// Sixteen columns at a time in float: sqrt(s) as s * rsqrt14(s) (relative
// error below 2^-14), s = 0 giving 0 (the estimate is taken of max(s,
// 1e-30), a normal float; below it the product is below sqrt(s)).
__attribute__((target("avx512f"))) void position_cell_bound_row_avx512(
    const float* input, const float* columns, std::size_t stride, int joints, int lo, int hi,
    double shrink, double margin, double* out) {
  const int count = hi - lo + 1;
  const __m512 tiny = _mm512_set1_ps(1e-30f);
  const __m512d scale = _mm512_set1_pd(shrink);
  const __m512d lowered = _mm512_set1_pd(margin);
  const __m512d zero = _mm512_setzero_pd();
  const __mmask8 all8 = 0xff;
  const __mmask16 all16 = 0xffff;
  for (int k = 0; k < count; k += 16) {
    const __mmask16 mask = count - k >= 16 ? static_cast<__mmask16>(0xffff)
                                           : static_cast<__mmask16>((1u << (count - k)) - 1);
    __m512 sum = _mm512_setzero_ps();
    for (int q = 0; q < joints; ++q) {
      const float* b = columns + static_cast<std::size_t>(q) * 3 * stride + lo + k;
      const __m512 dx = _mm512_sub_ps(_mm512_set1_ps(input[3 * q]), _mm512_maskz_loadu_ps(mask, b));
      const __m512 dy =
          _mm512_sub_ps(_mm512_set1_ps(input[3 * q + 1]), _mm512_maskz_loadu_ps(mask, b + stride));
      const __m512 dz = _mm512_sub_ps(_mm512_set1_ps(input[3 * q + 2]),
                                      _mm512_maskz_loadu_ps(mask, b + 2 * stride));
      __m512 d2 = _mm512_mul_ps(dx, dx);
      d2 = _mm512_fmadd_ps(dy, dy, d2);
      d2 = _mm512_fmadd_ps(dz, dz, d2);
      const __m512 root =
          _mm512_mul_ps(d2, _mm512_maskz_rsqrt14_ps(all16, _mm512_maskz_max_ps(all16, d2, tiny)));
      sum = _mm512_add_ps(sum, root);
    }
    // Widened through memory and the maskz_ form with every lane set: the
    // casts and the plain form pass an undefined vector that GCC 12 warns about.
    alignas(64) float lanes[16];
    _mm512_store_ps(lanes, sum);
    const __m512d lo8 = _mm512_maskz_cvtps_pd(all8, _mm256_load_ps(lanes));
    const __m512d hi8 = _mm512_maskz_cvtps_pd(all8, _mm256_load_ps(lanes + 8));
    const __m512d v0 = _mm512_maskz_max_pd(all8, _mm512_fmsub_pd(lo8, scale, lowered), zero);
    const __m512d v1 = _mm512_maskz_max_pd(all8, _mm512_fmsub_pd(hi8, scale, lowered), zero);
    _mm512_mask_storeu_pd(out + k, static_cast<__mmask8>(mask & 0xff), v0);
    _mm512_mask_storeu_pd(out + k + 8, static_cast<__mmask8>(mask >> 8), v1);
  }
}
#endif

#if defined(__x86_64__)
// Eight values at a time: the conversion and the running max of |x|.
__attribute__((target("avx512f"))) double positions_to_float_avx512(const double* values,
                                                                    std::size_t count, float* out) {
  const __m512i abs_mask = _mm512_set1_epi64(0x7fffffffffffffffLL);
  const __mmask8 all = 0xff;
  __m512d largest = _mm512_setzero_pd();
  std::size_t k = 0;
  for (; k + 8 <= count; k += 8) {
    const __m512d x = _mm512_loadu_pd(values + k);
    _mm256_storeu_ps(out + k, _mm512_maskz_cvtpd_ps(all, x));
    largest = _mm512_maskz_max_pd(
        all, largest, _mm512_castsi512_pd(_mm512_and_si512(_mm512_castpd_si512(x), abs_mask)));
  }
  double tail = 0.0;
  for (; k < count; ++k) {
    out[k] = static_cast<float>(values[k]);
    tail = std::max(tail, std::fabs(values[k]));
  }
  // Through memory: _mm512_reduce_max_pd passes an undefined vector GCC 12 warns about.
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, largest);
  for (double v : lanes) tail = std::max(tail, v);
  return tail;
}
#endif

// The absolute part of the margin, computed here (a default-target function:
// no FMA contraction) for every build alike.
double position_margin(double magnitude) {
  return kFloatRoundDistance * magnitude + kFloatRoundFloor;
}

}  // namespace

void position_block_bounds(const double* best, int joints, double magnitude, double* sums) {
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return position_block_bounds_avx512(best, joints, position_margin(magnitude), sums);
#endif
  for (int l = 0; l < kJointBlock; ++l) sums[l] = 0.0;
  for (int q = 0; q < joints; ++q) {
    for (int l = 0; l < kJointBlock; ++l)
      sums[l] += position_joint_lower_bound(best[q * kJointBlock + l], magnitude);
  }
}

void position_best_block(const float* input, int joints, const float* columns, std::size_t stride,
                         int j0, int count, int r0, int r1, const int* band_lo, const int* band_hi,
                         double* best) {
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512)
    return position_best_block_avx512(input, joints, columns, stride, j0, count, r0, r1, band_lo,
                                      band_hi, best);
#endif
  position_best_block_generic(input, joints, columns, stride, j0, count, r0, r1, band_lo, band_hi,
                              best);
}

void position_best_block_portable(const float* input, int joints, const float* columns,
                                  std::size_t stride, int j0, int count, int r0, int r1,
                                  const int* band_lo, const int* band_hi, double* best) {
  position_best_block_generic(input, joints, columns, stride, j0, count, r0, r1, band_lo, band_hi,
                              best);
}

double position_joint_lower_bound(double best_sq, double magnitude) {
  const double d = std::sqrt(best_sq * kFloatSquareShrink) - position_margin(magnitude);
  return d > 0.0 ? d : 0.0;
}

double position_cell_shrink(int joints) { return 1.0 - 6.2e-5 - (joints + 10) * 6e-8; }

void position_cell_bound_row(const float* input, const float* columns, std::size_t stride,
                             int joints, int lo, int hi, double magnitude, double* out) {
  if (hi < lo) return;
  const double margin = joints * position_margin(magnitude);
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512)
    return position_cell_bound_row_avx512(input, columns, stride, joints, lo, hi,
                                          position_cell_shrink(joints), margin, out);
#endif
  position_cell_bound_row_portable(input, columns, stride, joints, lo, hi, magnitude, out);
}

// Double arithmetic and exact square roots on the float values: within the
// same margin (its only rounding is far below the float one).
__attribute__((target_clones("avx2", "default"))) void position_cell_bound_row_portable(
    const float* input, const float* columns, std::size_t stride, int joints, int lo, int hi,
    double magnitude, double* out) {
  const int count = hi - lo + 1;
  const double shrink = position_cell_shrink(joints);
  const double margin = joints * position_margin(magnitude);
  for (int k = 0; k < count; ++k) out[k] = 0.0;
  for (int q = 0; q < joints; ++q) {
    const double a0 = input[3 * q], a1 = input[3 * q + 1], a2 = input[3 * q + 2];
    const float* b0 = columns + static_cast<std::size_t>(q) * 3 * stride + lo;
    const float* b1 = b0 + stride;
    const float* b2 = b0 + 2 * stride;
    for (int k = 0; k < count; ++k) {
      const double dx = a0 - b0[k], dy = a1 - b1[k], dz = a2 - b2[k];
      out[k] += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
  }
  for (int k = 0; k < count; ++k) {
    const double v = out[k] * shrink - margin;
    out[k] = v > 0.0 ? v : 0.0;
  }
}

double positions_to_float(const double* values, std::size_t count, float* out) {
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512) return positions_to_float_avx512(values, count, out);
#endif
  double largest = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    out[k] = static_cast<float>(values[k]);
    largest = std::max(largest, std::fabs(values[k]));
  }
  return largest;
}

}  // namespace motionsim::detail
