#pragma once
// Dynamic time warping (eqs. 6 and 7 of the paper) of an input clip onto a
// target clip, and applying the resulting path.

#include <cstdint>
#include <optional>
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
  // Refuse (Error(kUsage), saying the memory needed and suggesting a band)
  // when the cells to store exceed this.
  std::int64_t max_cells = std::int64_t{1} << 28;
};

struct DtwResult {
  // Path cells (input_frame, target_frame) from (0, 0) to (m-1, n-1).
  std::vector<std::pair<int, int>> path;
  double total_cost = 0.0;  // accumulated cost at (m-1, n-1)
  // For each target frame, the first input frame matched to it.
  std::vector<int> input_frame_of_target;
};

// `joints.a` indexes the input's skeleton, `joints.b` the target's.
DtwResult dynamic_time_warp(const Motion& input, const Motion& target, const JointPairing& joints,
                            const DtwOptions& options = {});

// The aligned clip: target's frame count, frame j = input frame
// input_frame_of_target[j], input's skeleton and frame rate of the target.
Motion apply_time_warp(const Motion& input, const DtwResult& warp, double target_fps);

}  // namespace motionsim
