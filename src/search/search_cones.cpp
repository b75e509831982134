// The joint cones of the search's first per-frame stage (docs/search.md,
// "joint_cones"): per joint and short segment of a library clip, a centre
// quaternion and the angular radius that holds the segment's frames, and the
// bound of the best |dot| a query frame can reach inside the cones a warping
// window touches. Read from the summaries, so a far clip leaves before its
// rotations are read.

#include <algorithm>
#include <cmath>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "search/search_blocks.h"
#include "search/search_bounds.h"

namespace motionsim::detail {

namespace {
// x rounded to a float no larger (direction < 0) or no smaller (> 0) than x.
double round_to_float(double x, int direction) {
  float f = static_cast<float>(x);
  if (direction < 0 && f > x) f = std::nextafter(f, -1.0f);
  if (direction > 0 && f < x) f = std::nextafter(f, 2.0f);
  return f;
}
}  // namespace

int cone_frames(double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) return kSegmentFrames / 4;
  const long frames = std::lround(fps * kConeSeconds);
  return static_cast<int>(std::clamp<long>(frames, 1, kSegmentFrames));
}

void append_cones(const double* prepared, int frames, int joints, int length,
                  std::vector<double>& out) {
  for (int first = 0; first < frames; first += length) {
    const int last = std::min(frames, first + length) - 1;
    for (int q = 0; q < joints; ++q) {
      const double* p0 = prepared + (static_cast<std::size_t>(first) * joints + q) * 4;
      // The centre: the mean of the segment's quaternions, each taken on the
      // first one's side (q and -q are one rotation), normalized. Any unit
      // centre gives a valid cone; this one keeps the radius small.
      double c[4] = {0.0, 0.0, 0.0, 0.0};
      for (int f = first; f <= last; ++f) {
        const double* p = prepared + (static_cast<std::size_t>(f) * joints + q) * 4;
        const double side = p[0] * p0[0] + p[1] * p0[1] + p[2] * p0[2] + p[3] * p0[3];
        const double sign = side < 0.0 ? -1.0 : 1.0;
        for (int v = 0; v < 4; ++v) c[v] += sign * p[v];
      }
      double norm = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
      // Rounded to float (what the single-precision kernel reads exactly);
      // the radius is measured from the rounded centre's direction.
      float rounded[4];
      for (int v = 0; v < 4; ++v)
        rounded[v] = static_cast<float>(norm > 1e-6 ? c[v] / norm : p0[v]);
      for (int v = 0; v < 4; ++v) c[v] = rounded[v];
      norm = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
      // cos of the radius: the least computed |c.p| / |c| over the frames,
      // lowered by kDotSlack so that it is at most every true one, then
      // rounded down to a float.
      double least = 1.0;
      for (int f = first; f <= last; ++f) {
        const double* p = prepared + (static_cast<std::size_t>(f) * joints + q) * 4;
        least = std::min(least,
                         std::fabs(c[0] * p[0] + c[1] * p[1] + c[2] * p[2] + c[3] * p[3]) / norm);
      }
      const double cos_r = round_to_float(std::max(0.0, least - kDotSlack), -1);
      // sin of that radius (of the stored cos), raised past the rounding of
      // the product and the square root, then rounded up to a float: the
      // bound only grows with it.
      const double sin_r = std::min(
          1.0, round_to_float(std::sqrt((1.0 - cos_r) * (1.0 + cos_r)) * (1.0 + 1e-15), 1));
      out.insert(out.end(), {c[0], c[1], c[2], c[3], cos_r, sin_r});
    }
  }
}

namespace {

// Lanes k of the block whose window meets cone s: lo[k] <= s <= hi[k].
inline unsigned cone_mask(const int* lo, const int* hi, int count, int s) {
  unsigned mask = 0;
  for (int k = 0; k < count; ++k) mask |= (lo[k] <= s && s <= hi[k] ? 1u : 0u) << k;
  return mask;
}

// cos(max(0, theta(c, r) - rho)) at the raised |dot| d (docs/search.md).
inline double cone_dot(double d, double cos_r, double sin_r) {
  d = std::min(1.0, d + kConeDotSlack);
  return d > cos_r ? 1.0 : d * cos_r + std::sqrt((1.0 - d) * (1.0 + d)) * sin_r;
}

void cone_best_block_generic(const double* cones, int joints, const double* columns,
                             std::size_t stride, int j0, int count, const int* lo, const int* hi,
                             double* best) {
  for (int q = 0; q < joints; ++q) {
    for (int k = 0; k < count; ++k) {
      const double* r = columns + static_cast<std::size_t>(q) * 4 * stride + j0 + k;
      double b = 0.0;
      for (int s = lo[k]; s <= hi[k]; ++s) {
        const double* c = cones + (static_cast<std::size_t>(s) * joints + q) * kConeWidth;
        const double d =
            std::fabs(c[0] * r[0] + c[1] * r[stride] + c[2] * r[2 * stride] + c[3] * r[3 * stride]);
        b = std::max(b, cone_dot(d, c[4], c[5]));
      }
      best[q * kJointBlock + k] = b + kConeRoundSlack;
    }
  }
}

#if defined(__x86_64__)
__attribute__((target("avx512f"))) void cone_best_block_avx512(const float* cones, int joints,
                                                               const float* columns,
                                                               std::size_t stride, int j0,
                                                               int count, const int* lo,
                                                               const int* hi, double* best) {
  const int s0 = lo[0];
  const int s1 = hi[count - 1];
  thread_local std::vector<__mmask16> masks;
  masks.resize(static_cast<std::size_t>(s1 - s0 + 1));
  for (int s = s0; s <= s1; ++s)
    masks[s - s0] = static_cast<__mmask16>(cone_mask(lo, hi, count, s));
  const __m512i abs_mask = _mm512_set1_epi32(0x7fffffff);
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 slack = _mm512_set1_ps(static_cast<float>(kConeDotSlack));
  for (int q = 0; q < joints; ++q) {
    __m512 r[4];
    load_block_columns(columns + static_cast<std::size_t>(q) * 4 * stride + j0, stride, count, r);
    const __m512 r0 = r[0], r1 = r[1], r2 = r[2], r3 = r[3];
    __m512 acc = _mm512_setzero_ps();
    for (int s = s0; s <= s1; ++s) {
      const float* c = cones + (static_cast<std::size_t>(s) * joints + q) * kConeWidth;
      __m512 dot = _mm512_mul_ps(_mm512_set1_ps(c[0]), r0);
      dot = _mm512_fmadd_ps(_mm512_set1_ps(c[1]), r1, dot);
      dot = _mm512_fmadd_ps(_mm512_set1_ps(c[2]), r2, dot);
      dot = _mm512_fmadd_ps(_mm512_set1_ps(c[3]), r3, dot);
      __m512 d = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(dot), abs_mask));
      d = _mm512_maskz_min_ps(0xffff, _mm512_add_ps(d, slack), one);
      const __m512 cos_r = _mm512_set1_ps(c[4]);
      const __m512 sin_r = _mm512_set1_ps(c[5]);
      const __m512 sine =
          _mm512_maskz_sqrt_ps(0xffff, _mm512_mul_ps(_mm512_sub_ps(one, d), _mm512_add_ps(one, d)));
      __m512 f = _mm512_fmadd_ps(d, cos_r, _mm512_mul_ps(sine, sin_r));
      f = _mm512_mask_mov_ps(f, _mm512_cmp_ps_mask(d, cos_r, _CMP_GT_OQ), one);
      acc = _mm512_mask_max_ps(acc, masks[s - s0], acc, f);
    }
    alignas(64) float lanes[kJointBlock];
    _mm512_store_ps(lanes, acc);
    for (int k = 0; k < kJointBlock; ++k) best[q * kJointBlock + k] = lanes[k] + kConeRoundSlack;
  }
}
#endif

void lane_ranges(int j0, int count, const int* row_lo, const int* row_hi, int length, int* lo,
                 int* hi) {
  for (int k = 0; k < count; ++k) {
    lo[k] = row_lo[j0 + k] / length;
    hi[k] = row_hi[j0 + k] / length;
  }
}

}  // namespace

bool cone_blocks_in_float() {
#if defined(__x86_64__)
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  return avx512;
#else
  return false;
#endif
}

void cone_best_block(const double* cones, const float* cones_f, int joints, const double* columns,
                     std::size_t stride, const float* columns_f, std::size_t stride_f, int j0,
                     int count, const int* row_lo, const int* row_hi, int length, double* best) {
  int lo[kJointBlock];
  int hi[kJointBlock];
  lane_ranges(j0, count, row_lo, row_hi, length, lo, hi);
#if defined(__x86_64__)
  if (cone_blocks_in_float())
    return cone_best_block_avx512(cones_f, joints, columns_f, stride_f, j0, count, lo, hi, best);
#endif
  (void)cones_f;
  (void)columns_f;
  (void)stride_f;
  cone_best_block_generic(cones, joints, columns, stride, j0, count, lo, hi, best);
}

void cone_best_block_portable(const double* cones, int joints, const double* columns,
                              std::size_t stride, int j0, int count, const int* row_lo,
                              const int* row_hi, int length, double* best) {
  int lo[kJointBlock];
  int hi[kJointBlock];
  lane_ranges(j0, count, row_lo, row_hi, length, lo, hi);
  cone_best_block_generic(cones, joints, columns, stride, j0, count, lo, hi, best);
}

}  // namespace motionsim::detail
