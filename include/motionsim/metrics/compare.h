#pragma once
// Comparing one pair of clips the way `motionsim compare` does: bring the
// first clip to the second's length (uniform or dynamic time warping), pair
// their joints, and score the pair with any of the 19 metrics.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/skeleton/joint_map.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim {

// How the first clip is brought to the second's frame count.
enum class WarpMode : unsigned char {
  kUtw,   // resampled uniformly (resample_uniform) when the lengths differ
  kNone,  // used as it is; clips of different lengths are refused
  kDtw,   // aligned by dynamic time warping (whatever the lengths)
};
std::string_view warp_mode_name(WarpMode mode);  // "utw" / "none" / "dtw"
std::optional<WarpMode> parse_warp_mode(std::string_view name);

// The metrics named, in the order given (repeats kept). Throws
// Error(kInvalidArgument) on the field "metrics" for an unknown name,
// listing the valid ones.
std::vector<Metric> parse_metrics(std::span<const std::string> names);
// The metrics named, in Table 1 order, each once; all 19 when `names` is
// empty. Throws as parse_metrics.
std::vector<Metric> select_metrics(std::span<const std::string> names);

struct CompareOptions {
  std::vector<Metric> metrics;  // in the order to report; empty: all 19
  WarpMode warp = WarpMode::kUtw;
  UtwMode utw = UtwMode::kSlerp;
  // Cost, band and memory limit of the alignment under kDtw (none by
  // default: the whole cost matrix, as `motionsim compare` aligns).
  DtwOptions dtw;
  JointSelection joints;
  // Joint maps of the two rigs (see pair_joints).
  JointMapOverrides joint_map_a;
  JointMapOverrides joint_map_b;
};

struct CompareResult {
  int frames = 0;       // frames scored (b's frame count)
  JointPairing joints;  // the joints measured, a's and b's indices
  std::vector<Metric> metrics;
  std::vector<MetricScore> scores;  // one per metric
};

// `source_a` and `source_b` name the clips in error messages (their paths).
// Throws what pair_joints, the warps and PairScorer throw: Error(kIncompatible)
// for joints missing on a rig or, under kNone, clips of different lengths.
CompareResult compare_motions(const Motion& a, const Motion& b, const CompareOptions& options,
                              const std::string& source_a = "first clip",
                              const std::string& source_b = "second clip");

}  // namespace motionsim
