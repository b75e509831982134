#include "warp/dtw_kernel.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "motionsim/core/error.h"

namespace motionsim::detail {
namespace {

// Predecessor codes, in the order ties are broken.
constexpr std::uint8_t kDiagonal = 0;  // (i-1, j-1)
constexpr std::uint8_t kUp = 1;        // (i-1, j)
constexpr std::uint8_t kLeft = 2;      // (i, j-1)
constexpr std::uint8_t kStart = 3;     // (0, 0)

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rows accumulated together. Each cell waits for its left neighbour (add +
// compare/select, ~7 cycles), so one row at a time is a single serial chain;
// with several rows in one column loop the chains are independent and the
// out-of-order core overlaps them.
constexpr int kBlockRows = 4;

// One cell of eq. 6, branch-free, with the documented tie order (diagonal,
// then up, then left): the comparisons are data-dependent and mispredict
// often as branches. Strict `<` keeps the earlier candidate on ties.
inline double dtw_cell(double cost, double diagonal, double up, double left, std::uint8_t& choice) {
  const bool up_wins = up < diagonal;
  double best = up_wins ? up : diagonal;
  std::uint8_t c = up_wins ? kUp : kDiagonal;
  const bool left_wins = left < best;
  best = left_wins ? left : best;
  c = left_wins ? kLeft : c;
  choice = c;
  return cost + best;
}

void fill_checked_row(const DtwRowCost& row_cost, int row, int lo, int hi, double* out) {
  row_cost(row, lo, hi, out);
  // Every cost finite: c * 0 is 0, or NaN for an infinite or NaN c, and a
  // NaN stays in a sum. Eight independent sums, so the loop vectorizes (one
  // running sum would be a serial chain of additions).
  constexpr int kLanes = 8;
  double probe[kLanes] = {};
  const int count = hi - lo + 1;
  int j = 0;
  for (; j + kLanes <= count; j += kLanes) {
    for (int l = 0; l < kLanes; ++l) probe[l] += out[j + l] * 0.0;
  }
  for (; j < count; ++j) probe[0] += out[j] * 0.0;
  double total = 0.0;
  for (double p : probe) total += p;
  if (total != 0.0) {
    throw Error(ErrorCode::kInvalidInput, "DTW cost is not finite for input frame " + std::to_string(row) +
                                              " (a rotation or position is NaN or infinite)");
  }
}

// Rows i .. i + R - 1 over `count` columns from lo (the union of their
// bands), every pointer starting at column lo: prev[k] = T[i-1][lo+k-1];
// cost[r][k] = C[i+r][lo+k], +infinity outside row i+r's band, which makes T
// infinite there exactly as the unstored cells are; step[r][k] receives the
// choice of cell (i+r, lo+k). Writes T[i+R-1][lo+k] to out[k + 1].
template <int R>
void accumulate_rows(const double* __restrict prev, const double* const* cost, std::uint8_t* const* step, int count,
                     double* __restrict out) {
  double left[R];      // T[i+r][j-1]
  double diagonal[R];  // T[i+r-1][j-1], for r >= 1
  for (int r = 0; r < R; ++r) {
    left[r] = kInf;  // column lo-1 is outside every row's band
    diagonal[r] = kInf;
  }
  for (int k = 0; k < count; ++k) {
    double up = prev[k + 1];
    double diag = prev[k];
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      if (r > 0) {
        // Row r-1 at this column is this row's `up` now and its diagonal
        // one column on.
        diag = diagonal[r];
        diagonal[r] = up;
      }
      std::uint8_t choice;
      const double value = dtw_cell(cost[r][k], diag, up, left[r], choice);
      step[r][k] = choice;
      left[r] = value;
      up = value;
    }
    out[k + 1] = left[R - 1];
  }
}

}  // namespace

DtwResult run_dtw(const DtwBand& band, const DtwRowCost& row_cost) {
  const int m = band.rows;
  const int n = band.cols;
  const std::size_t width = static_cast<std::size_t>(n);
  std::vector<std::uint8_t> step(static_cast<std::size_t>(band.cells));
  // T rows shifted by one column: slot 0 is column -1, always +infinity.
  // Cells outside the band stay +infinity, so they are never chosen.
  std::vector<double> prev(width + 1, kInf);
  std::vector<double> cur(width + 1, kInf);
  // Costs of a block of rows, each indexed by absolute column.
  std::vector<double> cost(width * kBlockRows, kInf);
  std::vector<std::uint8_t> step_scratch(width * kBlockRows);

  // Row 0: T[0][0] = C[0][0] (no predecessor), then only left steps.
  {
    const int hi = band.hi[0];
    fill_checked_row(row_cost, 0, 0, hi, cost.data());
    std::uint8_t* row_step = step.data();
    double left = cost[0];
    prev[1] = left;
    row_step[0] = kStart;
    for (int j = 1; j <= hi; ++j) {
      left += cost[j];
      prev[j + 1] = left;
      row_step[j] = kLeft;
    }
  }
  // Columns last written to each T buffer; +infinity elsewhere.
  int prev_lo = 0;
  int prev_hi = band.hi[0];
  int cur_lo = 0;
  int cur_hi = -1;
  for (int i = 1; i < m;) {
    const int rows = std::min(kBlockRows, m - i);
    const int lo = band.lo[i];
    const int hi = band.hi[i + rows - 1];
    // Rows with the same band as the whole block (every row when there is
    // no band) store their choices in place; the others go through scratch
    // rows. Costs are padded with +infinity to the block's columns.
    const double* row_costs[kBlockRows];
    std::uint8_t* row_steps[kBlockRows];
    for (int r = 0; r < rows; ++r) {
      const int row = i + r;
      const int row_lo = band.lo[row];
      const int row_hi = band.hi[row];
      double* c = cost.data() + width * r;
      std::fill(c + lo, c + row_lo, kInf);
      fill_checked_row(row_cost, row, row_lo, row_hi, c + row_lo);
      std::fill(c + row_hi + 1, c + hi + 1, kInf);
      row_costs[r] = c + lo;
      const bool whole = row_lo == lo && row_hi == hi;
      row_steps[r] = whole ? step.data() + band.offset[row] : step_scratch.data() + width * r;
    }
    if (cur_hi >= cur_lo) std::fill(cur.begin() + cur_lo + 1, cur.begin() + cur_hi + 2, kInf);
    const int count = hi - lo + 1;
    switch (rows) {
      case 4:
        accumulate_rows<4>(prev.data() + lo, row_costs, row_steps, count, cur.data() + lo);
        break;
      case 3:
        accumulate_rows<3>(prev.data() + lo, row_costs, row_steps, count, cur.data() + lo);
        break;
      case 2:
        accumulate_rows<2>(prev.data() + lo, row_costs, row_steps, count, cur.data() + lo);
        break;
      default:
        accumulate_rows<1>(prev.data() + lo, row_costs, row_steps, count, cur.data() + lo);
        break;
    }
    static_assert(kBlockRows == 4, "the switch above covers 1 .. kBlockRows rows");
    for (int r = 0; r < rows; ++r) {
      const int row = i + r;
      const std::uint8_t* scratch = step_scratch.data() + width * r;
      if (row_steps[r] != scratch) continue;
      std::memcpy(step.data() + band.offset[row], scratch + (band.lo[row] - lo),
                  static_cast<std::size_t>(band.hi[row] - band.lo[row] + 1));
    }
    cur_lo = lo;
    cur_hi = hi;
    std::swap(prev, cur);
    std::swap(prev_lo, cur_lo);
    std::swap(prev_hi, cur_hi);
    i += rows;
  }

  DtwResult result;
  result.total_cost = prev[n];
  result.stored_cells = band.cells;
  result.band_half_width = band.half_width;
  int i = m - 1;
  int j = n - 1;
  result.path.reserve(static_cast<std::size_t>(m) + n);
  for (;;) {
    result.path.emplace_back(i, j);
    assert(j >= band.lo[i] && j <= band.hi[i]);
    const std::uint8_t choice = step[band.offset[i] + (j - band.lo[i])];
    if (choice == kStart) break;
    if (choice != kLeft) --i;
    if (choice != kUp) --j;
  }
  std::reverse(result.path.begin(), result.path.end());
  result.input_frame_of_target.assign(static_cast<std::size_t>(n), -1);
  for (const auto& [input_frame, target_frame] : result.path) {
    int& first = result.input_frame_of_target[target_frame];
    if (first < 0) first = input_frame;
  }
  return result;
}

}  // namespace motionsim::detail
