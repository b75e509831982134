#pragma once
// Dynamic time warping (eqs. 6 and 7 of the paper) of an input clip onto a
// target clip, and applying the resulting path. docs/dtw.md has the full
// definition; in short:
//  - C[i][j]: cost of input frame i against target frame j (DtwCost).
//  - T[0][0] = C[0][0]; T[i][j] = C[i][j] + min(T[i-1][j-1], T[i-1][j], T[i][j-1])
//    (cells outside the matrix or the band count as +infinity).
//  - The path is backtracked from (m-1, n-1) to (0, 0), each step going to
//    the predecessor with the smallest T; ties go to the diagonal first,
//    then (i-1, j), then (i, j-1). The result is deterministic.
//  - Band (optional, Sakoe-Chiba): cell (i, j) is kept when
//    |j - i * (n-1) / (m-1)| <= w, w = ceil(band * max(m, n)); only the band
//    is stored (two bits per cell: the predecessor chosen), so memory grows
//    with the band area, not with m x n.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string_view>
#include <utility>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim {

enum class DtwCost : unsigned char {
  kAngular,   // eq. 1 summed over the selected joints
  kPosition,  // root-relative joint position distance summed over the joints
};
std::string_view dtw_cost_name(DtwCost cost);
std::optional<DtwCost> parse_dtw_cost(std::string_view name);

struct DtwOptions {
  DtwCost cost = DtwCost::kAngular;
  // Sakoe-Chiba band half-width as a fraction of the longer length; none by default.
  std::optional<double> band;
  // Refuse (Error(kInvalidArgument), saying the memory needed and suggesting a band)
  // when the cells to store exceed this.
  std::int64_t max_cells = std::int64_t{1} << 28;
};

struct DtwResult {
  // Path cells (input_frame, target_frame) from (0, 0) to (m-1, n-1).
  std::vector<std::pair<int, int>> path;
  double total_cost = 0.0;  // accumulated cost at (m-1, n-1)
  // For each target frame, the first input frame matched to it.
  std::vector<int> input_frame_of_target;
  // Cells of the matrix inside the band (m * n without a band): the ones
  // whose predecessor choice is kept for backtracking, two bits each.
  std::int64_t stored_cells = 0;
  // Bytes those choices take: a quarter of stored_cells plus a few bytes per
  // row (docs/dtw.md, "Memory").
  std::int64_t stored_bytes = 0;
  // The band's half-width in cells, -1 without a band.
  int band_half_width = -1;
};

// `joints.a` indexes the input's skeleton, `joints.b` the target's.
DtwResult dynamic_time_warp(const Motion& input, const Motion& target, const JointPairing& joints,
                            const DtwOptions& options = {});

// The same recursion on a caller's cost matrix (rows: input frames, columns:
// target frames); options.cost is ignored. Throws Error(kInvalidArgument) for an empty
// or non-finite matrix, a bad band, or more cells than options.max_cells.
DtwResult dtw_from_cost_matrix(const Eigen::MatrixXd& cost, const DtwOptions& options = {});

// The aligned clip: target's frame count, frame j = input frame
// input_frame_of_target[j] (where several input frames match one target
// frame, the first of them); every joint's rotation, translation (the root's
// included) and Euler values are copied from that input frame. Input's
// skeleton, frame rate of the target. Throws Error(kInvalidArgument) when the warp
// refers to frames the input does not have.
Motion apply_time_warp(const Motion& input, const DtwResult& warp, double target_fps);

// The path as CSV: a header line `target_frame,input_frame`, then one line
// per path cell in path order (which is sorted by target frame, then input
// frame, because the path is monotone in both).
void write_warp_path_csv(const DtwResult& warp, std::ostream& out);

// Lock-step cost of two clips of equal length: the mean over frames of the
// DTW cell cost C[f][f] divided by the joint count, i.e. for kAngular the
// mean eq. 1 distance per joint and frame (0 = identical, 1 = opposite).
// Throws Error(kIncompatible) when the frame counts differ.
// The lock-step curve behind it: C[f][f] for every frame f (for kAngular,
// eq. 1 summed over the selected joints), so 0 where the clips agree at that
// frame. Throws Error(kIncompatible) when the frame counts differ.
std::vector<double> lockstep_frame_costs(const Motion& a, const Motion& b,
                                         const JointPairing& joints,
                                         DtwCost cost = DtwCost::kAngular);
double mean_lockstep_cost(const Motion& a, const Motion& b, const JointPairing& joints,
                          DtwCost cost = DtwCost::kAngular);

}  // namespace motionsim
