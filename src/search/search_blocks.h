#pragma once
// What the per-joint block kernels share (search_cell_bounds.cpp,
// search_cones.cpp, search_position_bounds.cpp): the lanes of a block of
// kJointBlock query columns that a range of columns covers, and, on
// AVX-512, the block's query columns of one joint loaded as one vector per
// component.

#include <algorithm>
#include <cstddef>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace motionsim::detail {

// Lanes k (bit k) of the block of columns j0 .. j0 + count - 1 whose column
// j0 + k lies in [lo, hi].
inline unsigned block_mask(int j0, int count, int lo, int hi) {
  const int first = std::max(0, lo - j0);
  const int last = std::min(count - 1, hi - j0);
  if (last < first) return 0;
  return ((2u << last) - 1u) & ~((1u << first) - 1u);
}

#if defined(__x86_64__)
// The block's first `count` (at most 16) query columns of one joint: W
// vectors, component c read from columns + c * stride, zero past count.
template <int W>
__attribute__((target("avx512f"))) inline void load_block_columns(const float* columns,
                                                                  std::size_t stride, int count,
                                                                  __m512 (&out)[W]) {
  const __mmask16 valid = static_cast<__mmask16>((1u << count) - 1u);
  for (int c = 0; c < W; ++c) out[c] = _mm512_maskz_loadu_ps(valid, columns + c * stride);
}
#endif

}  // namespace motionsim::detail
