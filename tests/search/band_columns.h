#pragma once
// Each query column's first and last band row, counted cell by cell: the
// tests' own count of what the engine's geometry derives with two pointers.

#include <algorithm>
#include <vector>

#include "warp/dtw_band.h"

namespace motionsim::testing {

struct BandColumns {
  std::vector<int> row_lo, row_hi;
};

inline BandColumns band_columns(const detail::DtwBand& band, int m, int n) {
  BandColumns out{std::vector<int>(n, m), std::vector<int>(n, -1)};
  for (int i = 0; i < m; ++i) {
    for (int j = band.lo[i]; j <= band.hi[i]; ++j) {
      out.row_lo[j] = std::min(out.row_lo[j], i);
      out.row_hi[j] = std::max(out.row_hi[j], i);
    }
  }
  return out;
}

}  // namespace motionsim::testing
