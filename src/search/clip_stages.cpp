// The stages of clip mode's cascade (docs/search.md, "Clip mode: the lower
// bounds"), each on one candidate.

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "motionsim/core/error.h"
#include "search/band_cell_costs.h"
#include "search/clip_engine.h"
#include "search/search_bounds.h"
#include "warp/dtw_kernel.h"

namespace motionsim::detail::clip_mode {

namespace {

// Abandoning on the path (docs/search.md, "Early abandoning"): once row
// hi(j) is done, path[j] is the least sum over columns 0..j of every
// monotone choice, and each column after j adds at least its bound from the
// stages before, so path[j] + (those bounds) is at most the path bound P of
// the whole band. It is at least the closed columns' minima (each term of a
// choice is at least its column's minimum): on real walks, whose best rows
// run backwards within the window, far higher.

// The exact cells' path sum and the DTW's sum add the same kind of terms in
// other orders; shrunk by this much the path bound stays below the DTW's
// rounded total (n J terms, each rounding at most 2^-53 relative).
constexpr double kExactPathShrink = 1.0 - 1e-9;

// suffix[j]: the sum of the columns' bounds from the stages before, over
// columns j..n-1 (the open columns' part of an abandoning test).
void sum_open_columns(Workspace& work, int n) {
  work.suffix.assign(n + 1, 0.0);
  for (int j = n - 1; j >= 0; --j) work.suffix[j] = work.suffix[j + 1] + work.column_bound[j];
}

// A pass over the band's rows (stage 5): every column's minimum and the
// monotone path start at +inf, the open columns' suffix from the stages before.
void start_row_pass(Workspace& work, int n) {
  work.column_min.assign(n, kInf);
  work.path.assign(n, kInf);
  sum_open_columns(work, n);
}

// The columns whose last band row is i close: each keeps the larger of the
// stages' bound before and this pass's column minimum, added to `closed`.
// Returns the abandoning bound after row i (the closed columns or the
// monotone path through them, whichever is larger, plus the open columns'
// suffix), or -1 when no column closed at this row.
double close_row_columns(const BandGeometry& g, int i, int n, int& next_column, double& closed,
                         Workspace& work) {
  const int before = next_column;
  while (next_column < n && g.row_hi[next_column] <= i) {
    double& bound = work.column_bound[next_column];
    bound = std::max(bound, work.column_min[next_column]);
    closed += bound;
    ++next_column;
  }
  if (next_column == before) return -1.0;
  return std::max(closed, work.path[next_column - 1]) + work.suffix[next_column];
}

// The per-block buffers of the per-joint stages (cones, stage 4).
void size_joint_blocks(Workspace& work, int joints) {
  work.block_best.resize(static_cast<std::size_t>(joints) * kJointBlock);
  work.u.resize(static_cast<std::size_t>(joints) * kJointBlock);
}

// Positions: library frames [0, rows) of the clip as float in
// bound_values_f, and bound_magnitude their largest |component|.
void position_rows(const ClipView& clip, int rows, Workspace& work) {
  if (rows <= work.bound_rows) return;
  const std::size_t per_row = 3 * static_cast<std::size_t>(clip.joint_count);
  const std::size_t first = per_row * work.bound_rows;
  work.bound_magnitude =
      std::max(work.bound_magnitude,
               positions_to_float(clip.positions.data() + first, per_row * rows - first,
                                  work.bound_values_f.data() + first));
  work.bound_rows = rows;
}

// Stage 5 for positions (docs/search.md, "column_minima"): per query frame,
// the minimum over its window of position_cell_bound_row's lower bound of
// the cells, and the monotone path over those bounds, closing columns and
// abandoning as fill_cells does on the exact cells. kUnavailable when the
// coordinates are too large for the float copies (the exact cells then).
enum class CheapCells { kUnavailable, kPassed, kPruned };
CheapCells position_cell_minima(const ClipView& clip, const BandGeometry& g,
                                const PreparedQuery& prepared, double scale, const TopK& top,
                                Workspace& work) {
  // Rows stage 4 converted may already be too large (it then took the double rows).
  if (prepared.magnitude > kFloatPositionLimit || work.bound_magnitude > kFloatPositionLimit)
    return CheapCells::kUnavailable;
  const int n = prepared.frames;
  const int joints = prepared.joints;
  const std::size_t components = 3 * static_cast<std::size_t>(joints);
  start_row_pass(work, n);
  work.row.resize(n);
  double closed = 0.0;
  int next_column = 0;
  for (int i = 0; i < clip.frame_count; ++i) {
    const int lo = g.band.lo[i];
    const int hi = g.band.hi[i];
    if (i >= work.bound_rows) {
      position_rows(clip, std::min(clip.frame_count, i + 16), work);
      if (work.bound_magnitude > kFloatPositionLimit) return CheapCells::kUnavailable;
    }
    position_cell_bound_row(work.bound_values_f.data() + static_cast<std::size_t>(i) * components,
                            prepared.component_major_f.data(), prepared.stride_f, joints, lo, hi,
                            work.bound_magnitude + prepared.magnitude, work.row.data());
    take_band_row(i, lo, hi, work.row.data(), work.column_bound.data(), work.column_min.data(),
                  work.path.data());
    const double partial = close_row_columns(g, i, n, next_column, closed, work);
    if (partial >= 0.0 && partial * scale > top.threshold()) return CheapCells::kPruned;
  }
  work.path_total = work.path[n - 1];
  return work.path_total * scale > top.threshold() ? CheapCells::kPruned : CheapCells::kPassed;
}

}  // namespace

double ClipEngine::segment_bound(int c, const BandGeometry& g, Workspace& work) {
  const int width = prepared_.width;
  const int joints = prepared_.joints;
  const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
  const std::size_t per_segment = per_joint * joints;
  const std::span<const double> stored = library_segments(c, work);
  work.column_bound.assign(query_.frame_count, 0.0);
  work.box.resize(per_segment);
  // Every segment's and joint's |dot| bound (angular) or squared gap
  // (positions), then their angles or roots in one pass, summed per segment
  // in joint order.
  const std::size_t segments = prepared_.segment_sizes.size();
  const bool angular = options_.by == DtwCost::kAngular;
  work.u.resize(segments * joints);
  for (std::size_t s = 0; s < segments; ++s) {
    merge_boxes(stored.data(), g.qseg_lo[s], g.qseg_hi[s], joints, width, work.box.data());
    for (int q = 0; q < joints; ++q) {
      const double* query_box = prepared_.segment_boxes.data() + per_segment * s + per_joint * q;
      const double* library_box = work.box.data() + per_joint * q;
      work.u[s * joints + q] =
          angular ? box_box_dot(query_box, library_box) : box_gap_sq(query_box, library_box);
    }
  }
  const int count = static_cast<int>(segments * joints);
  if (angular) {
    angle_bounds(work.u.data(), count, work.u.data());
  } else {
    square_roots(work.u.data(), count, work.u.data());
  }
  double total = 0.0;
  for (std::size_t s = 0; s < segments; ++s) {
    double segment = 0.0;
    for (int q = 0; q < joints; ++q) segment += work.u[s * joints + q];
    set_segment_columns(s, segment, work);
    total += segment * prepared_.segment_sizes[s];
  }
  return total * scale_;
}

void ClipEngine::set_segment_columns(std::size_t s, double value, Workspace& work) const {
  const int first = static_cast<int>(s) * kSegmentFrames;
  const int last = std::min(query_.frame_count, first + kSegmentFrames);
  for (int j = first; j < last; ++j) work.column_bound[j] = value;
}

bool ClipEngine::envelope_bound(int c, const BandGeometry& g, Workspace& work, TopK* top) {
  const ClipView& clip = library_.features(c, options_.by);  // its first frame is read
  const int width = prepared_.width;
  const int joints = prepared_.joints;
  const int n = query_.frame_count;
  const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
  const std::size_t per_segment = per_joint * joints;
  const std::span<const double> stored = library_segments(c, work);
  work.box.resize(per_segment);
  const bool angular = options_.by == DtwCost::kAngular;
  constexpr int kBlock = 32;
  work.u.resize(static_cast<std::size_t>(kBlock) * joints);
  // Column 0's exact cell first.
  std::vector<double>& first = work.segments_first;
  first.resize(static_cast<std::size_t>(width) * joints);
  const double* values = (angular ? clip.rotations : clip.positions).data();
  prepare_cost_input(values, joints, options_.by, first.data());
  double cell = 0.0;
  prepared_.columns.fill_row(first.data(), 0, 0, &cell);
  const double cell0 = cell - cell_slack_;
  sum_open_columns(work, n);
  double closed = 0.0;
  int last_lo = -1;
  int last_hi = -1;
  for (int j0 = 0; j0 < n; j0 += kBlock) {
    const int count = std::min(kBlock, n - j0);
    for (int k = 0; k < count; ++k) {
      const int j = j0 + k;
      if (g.seg_lo[j] != last_lo || g.seg_hi[j] != last_hi) {
        last_lo = g.seg_lo[j];
        last_hi = g.seg_hi[j];
        merge_boxes(stored.data(), last_lo, last_hi, joints, width, work.box.data());
      }
      // Each joint's |dot| bound (angular) or squared gap (positions);
      // their angles or roots for the whole block in one pass below.
      const double* value =
          prepared_.prepared.data() + static_cast<std::size_t>(j) * joints * width;
      double* u = work.u.data() + static_cast<std::size_t>(k) * joints;
      if (angular) {
        for (int q = 0; q < joints; ++q)
          u[q] = dot_box_bound(value + 4 * q, work.box.data() + 8 * q);
      } else {
        for (int q = 0; q < joints; ++q)
          u[q] = value_gap_sq(value + 3 * q, work.box.data() + 6 * q);
      }
    }
    if (angular) {
      angle_bounds(work.u.data(), count * joints, work.u.data());
    } else {
      square_roots(work.u.data(), count * joints, work.u.data());
    }
    // Summed in joint order, as joints_box_bound.
    for (int k = 0; k < count; ++k) {
      double sum = 0.0;
      for (int q = 0; q < joints; ++q) sum += work.u[static_cast<std::size_t>(k) * joints + q];
      double& bound = work.column_bound[j0 + k];
      bound = std::max(bound, sum);
    }
    if (j0 == 0) work.column_bound[0] = std::max(work.column_bound[0], cell0);
    for (int k = 0; k < count; ++k) closed += work.column_bound[j0 + k];
    if (top && (closed + work.suffix[j0 + count]) * scale_ > top->threshold()) return false;
  }
  return true;
}

std::span<const double> ClipEngine::library_segments(int c, Workspace& work) {
  const ClipView& clip = library_.clip(c);
  const int width = prepared_.width;
  const int joints = prepared_.joints;
  const std::size_t per_segment = 2 * static_cast<std::size_t>(width) * joints;
  const int segments = segment_count(clip.frame_count);
  std::span<const double> stored =
      stored_summary(options_.by == DtwCost::kAngular ? library_.summaries(c, options_.by).rot_seg
                                                      : library_.summaries(c, options_.by).pos_seg,
                     per_segment * segments);
  if (!stored.empty()) return stored;
  library_.features(c, options_.by);  // computed from the clip's data: verified first
  const std::vector<double> prepared = prepared_values(clip, options_.by);
  work.segments.clear();
  for (int s = 0; s < segments; ++s) {
    const int first = s * kSegmentFrames;
    append_box(prepared.data(), first, std::min(clip.frame_count, first + kSegmentFrames) - 1,
               joints, width, work.segments);
  }
  return work.segments;
}

std::span<const double> ClipEngine::library_cones(int c, Workspace& work, bool compute) {
  const ClipView& clip = library_.clip(c);
  const int length = cone_frames(clip.fps);
  const std::size_t size = static_cast<std::size_t>(cone_count(clip.frame_count, length)) *
                           prepared_.joints * kConeWidth;
  const std::span<const double> stored =
      stored_summary(library_.summaries(c, options_.by).rot_cone, size);
  if (!stored.empty() || !compute) return stored;
  library_.features(c, options_.by);  // computed from the clip's data: verified first
  const std::vector<double> prepared = prepared_values(clip, DtwCost::kAngular);
  work.cones.clear();
  append_cones(prepared.data(), clip.frame_count, prepared_.joints, length, work.cones);
  return work.cones;
}

// The end of a block of the per-joint stages (cones, stage 4): each column's
// angle bound from its joints' best |dot| (block_best, joint-major, raised
// by `slack`), kept in column_bound where larger and added to `closed` (the
// closed columns' running sum, in column order).
void ClipEngine::close_angle_block(Workspace& work, int joints, int j0, int count, double slack,
                                   double& closed) const {
  for (int k = 0; k < count; ++k) {
    for (int q = 0; q < joints; ++q) {
      work.u[static_cast<std::size_t>(k) * joints + q] =
          work.block_best[static_cast<std::size_t>(q) * kJointBlock + k] + slack;
    }
  }
  angle_bounds(work.u.data(), count * joints, work.u.data());
  for (int k = 0; k < count; ++k) {
    double t = 0.0;
    for (int q = 0; q < joints; ++q) t += work.u[static_cast<std::size_t>(k) * joints + q];
    double& bound = work.column_bound[j0 + k];
    bound = std::max(bound, t);
    closed += bound;
  }
}

bool ClipEngine::joint_cones(const ClipView& clip, const BandGeometry& g,
                             std::span<const double> cones, std::span<const float> kept,
                             Workspace& work, TopK* top) {
  const int n = query_.frame_count;
  const int joints = prepared_.joints;
  const int length = cone_frames(clip.fps);
  // The float copy of the cones, made a block at a time up to the last cone
  // the block reads: most clips leave after a block or two.
  const bool in_float = cone_blocks_in_float();
  const std::size_t per_cone = static_cast<std::size_t>(joints) * kConeWidth;
  std::size_t converted = 0;
  // The library's float copy (kept from query to query), else one made here.
  const bool have_kept = in_float && !kept.empty() && kept.size() == cones.size();
  if (have_kept) {
    converted = cones.size();
  } else if (in_float) {
    work.cones_f.resize(cones.size());
  }
  const float* cones_f = have_kept ? kept.data() : work.cones_f.data();
  sum_open_columns(work, n);
  size_joint_blocks(work, joints);
  double closed = 0.0;
  for (int j0 = 0; j0 < n; j0 += kJointBlock) {
    const int count = std::min(kJointBlock, n - j0);
    if (in_float) {
      const std::size_t needed =
          std::min(cones.size(), (g.row_hi[j0 + count - 1] / length + 1) * per_cone);
      for (; converted < needed; ++converted)
        work.cones_f[converted] = static_cast<float>(cones[converted]);
    }
    cone_best_block(cones.data(), cones_f, joints, prepared_.component_major.data(),
                    prepared_.stride, prepared_.component_major_f.data(), prepared_.stride_f, j0,
                    count, g.row_lo.data(), g.row_hi.data(), length, work.block_best.data());
    close_angle_block(work, joints, j0, count, 0.0, closed);
    if (top && (closed + work.suffix[j0 + count]) * scale_ > top->threshold()) return false;
  }
  return true;
}

void ClipEngine::bound_values(const ClipView& clip, Workspace& work) const {
  const std::size_t samples = static_cast<std::size_t>(clip.frame_count) * clip.joint_count;
  if (options_.by == DtwCost::kAngular) {
    work.bound_values.resize(samples * 4);
    work.bound_values_f.resize(samples * 4);
    work.bound_rows = 0;
  } else {
    // Converted to float on demand by stage 4 (position_rows).
    work.bound_values_f.resize(samples * 3);
    work.bound_rows = 0;
    work.bound_magnitude = 0.0;
  }
}

void ClipEngine::normalize_rows(const ClipView& clip, int rows, bool as_float,
                                Workspace& work) const {
  if (rows <= work.bound_rows) return;
  const std::size_t per_row = 4 * static_cast<std::size_t>(clip.joint_count);
  const std::size_t first = per_row * work.bound_rows;
  const std::size_t last = per_row * rows;
  normalize_for_bounds(clip.rotations.data() + first, (last - first) / 4,
                       work.bound_values.data() + first);
  // Stage 5 reads only the double values, and only after stage 4 has
  // converted every row it read; rows it normalizes beyond are not read in
  // float again.
  if (as_float) {
    for (std::size_t k = first; k < last; ++k) {
      work.bound_values_f[k] = static_cast<float>(work.bound_values[k]);
    }
  }
  work.bound_rows = rows;
}

bool ClipEngine::joint_minima(const ClipView& clip, const BandGeometry& g, Workspace& work,
                              TopK* top) {
  if (options_.by == DtwCost::kAngular) return joint_minima_angular(clip, g, work, top);
  // Positions: the per-joint minima of the squared distance in single
  // precision (position_best_block), a block of kJointBlock query columns at
  // a time, each lowered by the float copies' margin before it is summed;
  // abandons after each block. Coordinates too large for float squares
  // take the double rows below.
  if (prepared_.magnitude <= kFloatPositionLimit) {
    const int n = query_.frame_count;
    const int joints = prepared_.joints;
    sum_open_columns(work, n);
    size_joint_blocks(work, joints);
    double sums[kJointBlock];
    double closed = 0.0;
    int j0 = 0;
    for (; j0 < n; j0 += kJointBlock) {
      const int count = std::min(kJointBlock, n - j0);
      position_rows(clip, g.row_hi[j0 + count - 1] + 1, work);
      if (work.bound_magnitude > kFloatPositionLimit) break;
      position_best_block(work.bound_values_f.data(), joints, prepared_.component_major_f.data(),
                          prepared_.stride_f, j0, count, g.row_lo[j0], g.row_hi[j0 + count - 1],
                          g.band.lo.data(), g.band.hi.data(), work.block_best.data());
      position_block_bounds(work.block_best.data(), joints,
                            work.bound_magnitude + prepared_.magnitude, sums);
      for (int k = 0; k < count; ++k) {
        double& bound = work.column_bound[j0 + k];
        bound = std::max(bound, sums[k]);
        closed += bound;
      }
      if (top && (closed + work.suffix[j0 + count]) * scale_ > top->threshold()) return false;
    }
    if (j0 >= n) return true;
  }
  const int n = query_.frame_count;
  const int joints = prepared_.joints;
  const int components = prepared_.width * joints;
  const std::size_t stride = prepared_.stride;
  const double start = options_.by == DtwCost::kAngular ? 0.0 : kInf;
  work.joint_best.assign(stride * joints, start);
  sum_open_columns(work, n);
  double closed = 0.0;
  int next_column = 0;  // first column not yet closed
  int pending = 0;      // first closed column not yet bounded
  const bool angular = options_.by == DtwCost::kAngular;
  constexpr int kBatch = 16;  // columns bounded together (one vectorized acos pass)
  work.u.resize(static_cast<std::size_t>(kBatch + 1) * joints);
  for (int i = 0; i < clip.frame_count; ++i) {
    joint_best_row(clip.positions.data() + static_cast<std::size_t>(i) * components,
                   prepared_.component_major.data(), stride, joints, options_.by, g.band.lo[i],
                   g.band.hi[i], work.joint_best.data());
    while (next_column < n && g.row_hi[next_column] <= i) ++next_column;
    const bool last_row = i + 1 == clip.frame_count;
    if (next_column - pending < kBatch && !(last_row && next_column > pending)) continue;
    while (pending < next_column) {
      const int count = std::min(kBatch, next_column - pending);
      for (int k = 0; k < count; ++k) {
        for (int q = 0; q < joints; ++q) {
          work.u[static_cast<std::size_t>(k) * joints + q] =
              work.joint_best[static_cast<std::size_t>(q) * stride + pending + k];
        }
      }
      if (angular) {
        angle_bounds(work.u.data(), count * joints, work.u.data());
      } else {
        for (int v = 0; v < count * joints; ++v) work.u[v] = std::sqrt(work.u[v]);
      }
      for (int k = 0; k < count; ++k) {
        double t = 0.0;
        for (int q = 0; q < joints; ++q) t += work.u[static_cast<std::size_t>(k) * joints + q];
        double& bound = work.column_bound[pending + k];
        bound = std::max(bound, t);
        closed += bound;
      }
      pending += count;
    }
    if ((closed + work.suffix[next_column]) * scale_ > top->threshold()) return false;
  }
  return true;
}

bool ClipEngine::joint_minima_angular(const ClipView& clip, const BandGeometry& g, Workspace& work,
                                      TopK* top) {
  const int n = query_.frame_count;
  const int joints = prepared_.joints;
  sum_open_columns(work, n);
  size_joint_blocks(work, joints);
  double closed = 0.0;
  for (int j0 = 0; j0 < n; j0 += kJointBlock) {
    const int count = std::min(kJointBlock, n - j0);
    normalize_rows(clip, g.row_hi[j0 + count - 1] + 1, true, work);
    joint_best_block(work.bound_values_f.data(), joints, prepared_.component_major_f.data(),
                     prepared_.stride_f, j0, count, g.row_lo[j0], g.row_hi[j0 + count - 1],
                     g.band.lo.data(), g.band.hi.data(), work.block_best.data());
    close_angle_block(work, joints, j0, count, kFloatDotSlack, closed);
    if (top && (closed + work.suffix[j0 + count]) * scale_ > top->threshold()) return false;
  }
  return true;
}

bool ClipEngine::cell_bound_minima(const ClipView& clip, const BandGeometry& g, Workspace& work,
                                   TopK* top) {
  const int n = query_.frame_count;
  const int joints = prepared_.joints;
  const std::size_t components = static_cast<std::size_t>(prepared_.width) * joints;
  start_row_pass(work, n);
  work.row.assign(n, kInf);
  double closed = 0.0;
  int next_column = 0;
  for (int i = 0; i < clip.frame_count; ++i) {
    const int lo = g.band.lo[i];
    const int hi = g.band.hi[i];
    if (i >= work.bound_rows) normalize_rows(clip, std::min(clip.frame_count, i + 16), false, work);
    std::fill(work.row.begin() + lo, work.row.begin() + hi + 1, kInf);
    angular_cell_bound_row(work.bound_values.data() + static_cast<std::size_t>(i) * components,
                           prepared_.component_major.data(), prepared_.stride, joints, lo, hi,
                           work.row.data());
    take_band_row(i, lo, hi, work.row.data() + lo, work.column_bound.data(), work.column_min.data(),
                  work.path.data());
    const double partial = close_row_columns(g, i, n, next_column, closed, work);
    if (top && partial >= 0.0 && partial * scale_ > top->threshold()) return false;
  }
  work.path_total = work.path[n - 1];
  return !top || work.path_total * scale_ <= top->threshold();
}

bool ClipEngine::fill_cells(int c, const BandGeometry& g, Workspace& work, TopK* top,
                            Stage* out_stage) {
  const ClipView& clip = library_.clip(c);
  const int n = query_.frame_count;
  const int components = prepared_.width * prepared_.joints;
  if (work.prepared.empty()) work.prepared = prepared_values(clip, options_.by);
  if (top) {
    // Stage 5 on the cheap lower bound of the cells where the float copies
    // allow it; the exact cells then only for a clip that passed, for its DTW.
    const CheapCells cheap = position_cell_minima(clip, g, prepared_, scale_, *top, work);
    if (cheap == CheapCells::kPruned) {
      *out_stage = kColumnMinima;
      return false;
    }
    if (cheap == CheapCells::kPassed) top = nullptr;
  }
  work.cells.resize(static_cast<std::size_t>(g.band.cells));
  if (top) start_row_pass(work, n);
  double closed = 0.0;  // sum of the final column terms so far
  int next_column = 0;  // first column not yet final
  for (int i = 0; i < clip.frame_count; ++i) {
    double* row = work.cells.data() + g.band.offset[i];
    prepared_.columns.fill_row(work.prepared.data() + static_cast<std::size_t>(i) * components,
                               g.band.lo[i], g.band.hi[i], row);
    if (!top) continue;
    // Exact cells (positions: cell_slack_ is 0), so the path needs no slack.
    take_band_row(i, g.band.lo[i], g.band.hi[i], row, work.column_bound.data(),
                  work.column_min.data(), work.path.data());
    const int before = next_column;
    while (next_column < n && g.row_hi[next_column] <= i) {
      closed +=
          std::max(work.column_bound[next_column], work.column_min[next_column] - cell_slack_);
      ++next_column;
    }
    if (next_column != before && (std::max(closed, work.path[next_column - 1] * kExactPathShrink) +
                                  work.suffix[next_column]) *
                                         scale_ >
                                     top->threshold()) {
      *out_stage = kColumnMinima;
      return false;
    }
  }
  if (!top) return true;
  // The monotone path bound over the exact cells: the DTW is skipped when
  // even the cheapest monotone choice of one cell per column is too far.
  work.path_total = work.path[n - 1] * kExactPathShrink;
  if (work.path_total * scale_ > top->threshold()) {
    *out_stage = kColumnMinima;
    return false;
  }
  return true;
}

DtwResult ClipEngine::run_dtw_on_cells(const BandGeometry& g, const Workspace& work) const {
  return run_dtw(g.band, BandCellCosts(g.band, work.cells.data()));
}

}  // namespace motionsim::detail::clip_mode
