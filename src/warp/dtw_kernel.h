#pragma once
// The DTW recursion (eq. 6) and backtracking (eq. 7) over a band, whatever
// the cell cost.

#include <functional>

#include "motionsim/warp/dynamic_time_warp.h"
#include "warp/dtw_band.h"

namespace motionsim::detail {

// Fills out[0 .. hi - lo] with C[row][lo .. hi].
using DtwRowCost = std::function<void(int row, int lo, int hi, double* out)>;

// Runs the recursion a few rows at a time (independent dependency chains;
// same cells, same operations and ties as row by row), keeping two rows of
// T, the costs of one block of rows and one byte per band cell (the
// predecessor chosen), then backtracks. Throws Error(kInvalidInput)
// when a row of costs is not finite.
DtwResult run_dtw(const DtwBand& band, const DtwRowCost& row_cost);

}  // namespace motionsim::detail
