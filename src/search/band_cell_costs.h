#pragma once
// Band costs computed ahead of the DTW (search fills them row by row, to
// bound a candidate before its DTW runs), handed to the kernel as a
// DtwCostSource.

#include <cstddef>
#include <vector>

#include "warp/dtw_band.h"
#include "warp/dtw_cost.h"

namespace motionsim::detail {

// C[i][j] = cells[band.offset[i] + j - band.lo[i]] for j in the band of row
// i; the kernel never reads a cost outside the band, so those are 0.
class BandCellCosts final : public DtwCostSource {
 public:
  BandCellCosts(const DtwBand& band, const double* cells) : band_(band), cells_(cells) {}

  void fill_strip(int row0, int t0, int steps, double* out) const override {
    for (int s = 0; s < steps; ++s) {
      for (int r = 0; r < kDtwLanes; ++r) out[kDtwLanes * s + r] = cell(row0 + r, t0 + s - r);
    }
  }
  void fill_cells(const int* rows, const int* cols, int count, double* out) const override {
    for (int c = 0; c < count; ++c) out[c] = cell(rows[c], cols[c]);
  }
  bool nonnegative() const override { return true; }

 private:
  double cell(int row, int col) const {
    if (row < 0 || row >= band_.rows) return 0.0;
    const std::size_t i = static_cast<std::size_t>(row);
    if (col < band_.lo[i] || col > band_.hi[i]) return 0.0;
    return cells_[band_.offset[i] + (col - band_.lo[i])];
  }

  const DtwBand& band_;
  const double* cells_;
};

// Every band cell of a library clip (prepared input frames, row-major)
// against the query's columns, row by row.
inline std::vector<double> band_cells(const DtwBand& band, const DtwTargetColumns& columns,
                                      const std::vector<double>& prepared) {
  std::vector<double> cells(static_cast<std::size_t>(band.cells));
  const std::size_t width = static_cast<std::size_t>(columns.input_width());
  for (int i = 0; i < band.rows; ++i) {
    const std::size_t row = static_cast<std::size_t>(i);
    columns.fill_row(prepared.data() + row * width, band.lo[row], band.hi[row],
                     cells.data() + band.offset[row]);
  }
  return cells;
}

}  // namespace motionsim::detail
