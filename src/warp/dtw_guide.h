#pragma once
// A cheap, nearly optimal warping path to prune with: DTW of the two clips
// at a quarter of their frame rate, its path drawn back onto the full
// matrix. Any complete path inside the band bounds the best path's cost
// from above, so the kernel's pruning stays exact whatever this path is;
// the closer it is to the best, the more cells are pruned.

#include <utility>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "warp/dtw_band.h"

namespace motionsim::detail {

// Every `kDtwGuideStride`-th frame (and the last) of both clips.
inline constexpr int kDtwGuideStride = 4;

// The guide path from (0, 0) to (m - 1, n - 1), monotone, one cell per step
// and inside `band`; empty when it would not pay (clips under 64 frames, a
// band narrower than 0.3), or when the coarse band does not connect or the
// path would leave the band.
std::vector<std::pair<int, int>> dtw_guide_path(const Motion& input, const Motion& target,
                                                const JointPairing& joints,
                                                const DtwOptions& options, const DtwBand& band);

}  // namespace motionsim::detail
