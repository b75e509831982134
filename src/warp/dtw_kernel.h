#pragma once
// The DTW recursion (eq. 6) and backtracking (eq. 7) over a band, whatever
// the cell cost.
//
// How it runs: rows are taken kDtwLanes (8) at a time ("strips"), and a
// strip is walked along its anti-diagonals: at step t, lane r holds cell
// (i + r, t - r). The three predecessors of every cell of a step are then
// known from the two steps before it (lane r - 1 one step back is (i+r-1,
// t-r), two steps back (i+r-1, t-r-1); lane r one step back is (i+r,
// t-r-1)), so the whole step is one vector operation, with the documented
// comparisons and tie order per lane: the same cells, the same additions
// and the same choices as row by row. Costs come skewed the same way from
// a DtwCostSource. The predecessor choices are kept as two bits per cell
// (the two comparisons' outcomes), one byte per lane-mask per step.
//
// Pruning (exact): with non-negative costs, T never decreases along a path,
// so a cell whose T exceeds the cost UB of some complete path cannot be on
// the best path, and replacing such T by +infinity changes no T <= UB and
// no choice between them (PrunedDTW, Silva and Batista 2016). UB is the cost
// of the path that follows the band's diagonal, or of a guide path when that
// is cheaper (dtw_guide.h: DTW at a quarter of the frame rate). A strip
// starts at the first column where the row above has T <= UB and stops once
// all its lanes are
// above UB past that row's last such column; the cells skipped are never
// computed. If the final T exceeded UB (impossible unless UB were wrong),
// the DTW is run again without pruning.

#include <cstdint>
#include <span>
#include <utility>

#include "motionsim/warp/dynamic_time_warp.h"
#include "warp/dtw_band.h"
#include "warp/dtw_cost.h"

namespace motionsim::detail {

struct DtwRunStats {
  std::int64_t cells_computed = 0;  // lane-cells of the steps run, band or not
  bool pruned = false;              // pruning was used
  bool guided = false;              // with the guide path's cost as the bound
  bool rerun = false;               // the fallback without pruning ran
};

// Throws Error(kCorruptInput) when a cost inside the band is not finite.
// `prune` false: every band cell is computed (the tests compare both).
// `guide`: another complete path (from (0, 0) to (m-1, n-1), monotone, one
// cell per step, inside the band) whose cost may bound the best path more
// tightly than the diagonal's (dtw_guide.h); ignored if it is not such a
// path. The result does not depend on it, only the cells computed do.
DtwResult run_dtw(const DtwBand& band, const DtwCostSource& costs, bool prune = true,
                  DtwRunStats* out_stats = nullptr,
                  std::span<const std::pair<int, int>> guide = {});

// Bytes of predecessor storage run_dtw allocates for `band`: two bits per
// cell of every strip's steps (slightly more than the band's cells, as a
// strip spans its rows' bands plus the skew).
std::int64_t dtw_choice_bytes(const DtwBand& band);

}  // namespace motionsim::detail
