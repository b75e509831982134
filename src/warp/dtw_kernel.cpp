#include "warp/dtw_kernel.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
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

}  // namespace

DtwResult run_dtw(const DtwBand& band, const DtwRowCost& row_cost) {
  const int m = band.rows;
  const int n = band.cols;
  std::vector<std::uint8_t> step(static_cast<std::size_t>(band.cells));
  // T rows shifted by one column: slot 0 is column -1, always +infinity.
  // Cells outside the band stay +infinity, so they are never chosen.
  std::vector<double> prev(static_cast<std::size_t>(n) + 1, kInf);
  std::vector<double> cur(static_cast<std::size_t>(n) + 1, kInf);
  std::vector<double> cost(static_cast<std::size_t>(n));

  for (int i = 0; i < m; ++i) {
    const int lo = band.lo[i];
    const int hi = band.hi[i];
    row_cost(i, lo, hi, cost.data());
    double row_sum = 0.0;
    for (int j = lo; j <= hi; ++j) row_sum += cost[j - lo];
    if (!std::isfinite(row_sum)) {
      throw Error(ErrorCode::kInvalidInput,
                  "DTW cost is not finite for input frame " + std::to_string(i) +
                      " (a rotation or position is NaN or infinite)");
    }
    std::uint8_t* row_step = step.data() + band.offset[i];
    // `cur` still holds row i-2: clear it where that row was stored.
    if (i >= 2) std::fill(cur.begin() + band.lo[i - 2] + 1, cur.begin() + band.hi[i - 2] + 2, kInf);
    double left = kInf;  // T[i][lo-1]: outside the band or the matrix
    // Branch-free minimum with the documented tie order (diagonal, then up,
    // then left): the comparisons are data-dependent and mispredict often
    // as branches. Strict `<` keeps the earlier candidate on ties.
    for (int j = lo; j <= hi; ++j) {
      const double diagonal = prev[j];  // T[i-1][j-1]
      const double up = prev[j + 1];    // T[i-1][j]
      const bool up_wins = up < diagonal;
      double best = up_wins ? up : diagonal;
      std::uint8_t choice = up_wins ? kUp : kDiagonal;
      const bool left_wins = left < best;
      best = left_wins ? left : best;
      choice = left_wins ? kLeft : choice;
      left = cost[j - lo] + best;
      cur[j + 1] = left;
      row_step[j - lo] = choice;
    }
    if (i == 0) {
      // T[0][0] = C[0][0]: the start has no predecessor.
      cur[1] = cost[0];
      row_step[0] = kStart;
      // Recompute the rest of row 0 from the corrected start.
      left = cur[1];
      for (int j = 1; j <= hi; ++j) {
        left += cost[j];
        cur[j + 1] = left;
        row_step[j] = kLeft;
      }
    }
    std::swap(prev, cur);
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
