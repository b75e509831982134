#include "warp/dtw_guide.h"

#include <algorithm>

#include "motionsim/core/error.h"
#include "warp/dtw_cost.h"
#include "warp/dtw_kernel.h"

namespace motionsim::detail {
namespace {

// Clips shorter than this (frames) are aligned without a guide: the
// diagonal path bounds them well enough and the coarse run would not pay.
constexpr int kMinFramesForGuide = 64;
// Nor are bands narrower than this: every cell of a narrow band lies near
// the diagonal, where T is low, so next to nothing is pruned whatever the
// bound (a 0.1 band: 97% of its cells are computed with the guide, 100%
// without), and the coarse run costs 1/16 of the cells.
constexpr double kMinBandForGuide = 0.3;

// Frame f of the coarse clip is frame source_frame(f) of the clip.
int source_frame(int f, int frames) { return std::min(f * kDtwGuideStride, frames - 1); }
int coarse_frames(int frames) { return (frames - 1 + kDtwGuideStride - 1) / kDtwGuideStride + 1; }

Motion coarse_clip(const Motion& motion) {
  const int frames = coarse_frames(motion.frame_count());
  Motion out(motion.skeleton_ptr(), motion.fps() / kDtwGuideStride, frames, false);
  for (int f = 0; f < frames; ++f) {
    const int from = source_frame(f, motion.frame_count());
    for (int j = 0; j < motion.joint_count(); ++j) {
      out.rotation(f, j) = motion.rotation(from, j);
      out.translation(f, j) = motion.translation(from, j);
    }
  }
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> dtw_guide_path(const Motion& input, const Motion& target,
                                                const JointPairing& joints,
                                                const DtwOptions& options, const DtwBand& band) {
  const int m = input.frame_count();
  const int n = target.frame_count();
  if (m < kMinFramesForGuide || n < kMinFramesForGuide) return {};
  if (options.band && *options.band < kMinBandForGuide) return {};
  const Motion coarse_input = coarse_clip(input);
  const Motion coarse_target = coarse_clip(target);
  DtwBand coarse_band;
  try {
    coarse_band = make_dtw_band(coarse_input.frame_count(), coarse_target.frame_count(),
                                options.band, options.max_cells);
  } catch (const Error&) {
    return {};  // a band too narrow at a quarter of the frames: no guide
  }
  const DtwCostTable table(coarse_input, coarse_target, joints, options.cost);
  const DtwResult coarse = run_dtw(coarse_band, table);
  // Each coarse step, drawn as a staircase between the frames it stands
  // for: diagonal while both lag behind, then straight on.
  std::vector<std::pair<int, int>> path;
  path.reserve(static_cast<std::size_t>(m + n));
  path.emplace_back(0, 0);
  int i = 0;
  int j = 0;
  for (const auto& [ci, cj] : coarse.path) {
    const int to_i = source_frame(ci, m);
    const int to_j = source_frame(cj, n);
    while (i < to_i || j < to_j) {
      if (i < to_i) ++i;
      if (j < to_j) ++j;
      if (j < band.lo[i] || j > band.hi[i]) return {};
      path.emplace_back(i, j);
    }
  }
  return path;
}

}  // namespace motionsim::detail
