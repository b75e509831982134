// Clip mode's engine: candidates, their order, the cascade run per candidate.

#include "search/clip_engine.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <type_traits>

#include "motionsim/core/error.h"
#include "search/band_cell_costs.h"
#include "search/search_bounds.h"
#include "warp/dtw_kernel.h"

namespace motionsim::detail::clip_mode {

namespace {
std::vector<int> clip_lengths(const SearchLibrary& library) {
  std::vector<int> lengths;
  for (const ClipView& clip : library.clips()) lengths.push_back(clip.frame_count);
  return lengths;
}
}  // namespace

Workspace& thread_workspace() {
  thread_local Workspace work;
  return work;
}

void Workspace::release_buffers_above(std::size_t bytes) {
  const auto release = [bytes](auto& buffer) {
    if (buffer.capacity() * sizeof(buffer[0]) > bytes)
      std::decay_t<decltype(buffer)>().swap(buffer);
  };
  for (auto* b :
       {&prepared, &bound_values, &cells, &column_min, &column_bound, &suffix, &box, &segments,
        &segments_first, &joint_best, &u, &block_best, &row, &path, &cones, &key_dot, &key_norm})
    release(*b);
  release(bound_values_f);
  release(cones_f);
  release(aligned);
  release(aligned_positions);
}

ClipEngine::ClipEngine(const ClipView& query, const SearchLibrary& library,
                       const SearchOptions& options)
    : query_(query),
      library_(library),
      options_(options),
      prepared_(query, options.by),
      geometries_(clip_lengths(library), query.frame_count, options.band) {
  const int joints = query.joint_count;
  if (options.by == DtwCost::kAngular)
    keep_float_cones_ = cone_blocks_in_float() && library.count_search();
  scale_ = (1.0 - kRelativeSlack) / (static_cast<double>(joints) * query.frame_count);
  cell_slack_ = options.by == DtwCost::kAngular ? joints * kAngularCellSlack : 0.0;
}

std::vector<Ranked> ClipEngine::run(std::size_t capacity, SearchStats& stats) {
  std::vector<int> candidates;
  std::vector<bool> excluded(library_.size(), false);
  for (int e : options_.exclude) {
    if (e >= 0 && e < static_cast<int>(library_.size())) excluded[e] = true;
  }
  for (int c = 0; c < static_cast<int>(library_.size()); ++c) {
    if (excluded[c]) continue;
    if (!geometries_.usable(library_.clip(c).frame_count)) {
      ++stats.skipped;
      continue;
    }
    candidates.push_back(c);
  }
  stats.candidates = static_cast<std::int64_t>(candidates.size());
  // The threshold stays +inf until `capacity` distances are known, so when
  // every candidate is kept (a shortlist as large as the library) no bound
  // can prune and computing them would only cost.
  prune_ = options_.prune && capacity < candidates.size();
  TopK top(capacity);
  std::vector<double> first_bound(candidates.size(), 0.0);
  std::atomic<std::int64_t> pruned[kStageCount] = {};
  std::atomic<std::int64_t> computed{0};

  std::vector<double> order_key(candidates.size(), 0.0);
  run_in_arena(options_.threads, [&] {
    if (prune_) {
      tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
        const int c = candidates[k];
        thread_local std::vector<double> scratch;
        first_bound[k] =
            clip_box_bound_total(prepared_,
                                 clip_box(library_.clip(c), library_.summaries(c, options_.by),
                                          options_.by, scratch)) *
            scale_;
        order_key[k] = ordering_key(c, thread_workspace());
      });
    }
    // Candidates in order of a cheap estimate of their distance (ties:
    // index), so that good matches set a tight threshold early. Not a
    // bound: any order gives the same result, a good one fewer DTWs.
    std::vector<std::size_t> order(candidates.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return order_key[a] < order_key[b]; });
    // Every thread takes the next candidate of that order from one shared
    // counter, so that the best-ranked candidates (which set the
    // threshold) all come first; a split range would start the second
    // thread halfway down the order, with a loose threshold.
    std::atomic<std::size_t> next{0};
    const int workers = tbb::this_task_arena::max_concurrency();
    tbb::parallel_for(0, workers, [&](int) {
      Workspace& work = thread_workspace();
      for (;;) {
        const std::size_t r = next.fetch_add(1, std::memory_order_relaxed);
        if (r >= order.size()) break;
        const std::size_t k = order[r];
        const int c = candidates[k];
        if (prune_ && first_bound[k] > top.threshold()) {
          ++pruned[kClipBox];
          continue;
        }
        Stage stage = kStageCount;
        const double distance = evaluate(c, top, work, stage, r < kProbes, r >= kConeSkip);
        if (stage != kStageCount) {
          ++pruned[stage];
          continue;
        }
        ++computed;
        top.offer(distance, c);
      }
      // Kept between queries only up to 16 MB each; buffers this large cost
      // far more to fill than to map.
      work.release_buffers_above(std::size_t{16} << 20);
    });
  });
  for (int s = 0; s < kStageCount; ++s) stats.pruned.push_back({kStageNames[s], pruned[s].load()});
  stats.dtw_computed = computed.load();
  return top.sorted();
}

double ClipEngine::ordering_key(int c, Workspace& work) {
  const int width = prepared_.width;
  const int joints = prepared_.joints;
  const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
  const std::size_t per_segment = per_joint * joints;
  const std::span<const double> stored = library_segments(c, work);
  const auto library_segments_n = static_cast<std::ptrdiff_t>(stored.size() / per_segment);
  const std::size_t query_segments = prepared_.segment_sizes.size();
  const auto matched = [&](std::size_t s) {
    const auto t = std::min<std::ptrdiff_t>(
        library_segments_n - 1,
        static_cast<std::ptrdiff_t>((2 * s + 1) * library_segments_n / (2 * query_segments)));
    return stored.data() + per_segment * static_cast<std::size_t>(t);
  };
  double key = 0.0;
  if (options_.by == DtwCost::kAngular) {
    // Every segment's and joint's dot and squared norms first, then their
    // square roots and quotients in one vectorized pass (the scalar loop
    // waited on each one's sqrt and division), summed in the same order.
    const std::size_t count = query_segments * joints;
    work.key_dot.resize(count);
    work.key_norm.resize(count);
    for (std::size_t s = 0; s < query_segments; ++s) {
      const double* b = matched(s);
      for (int q = 0; q < joints; ++q) {
        const double* qb = b + per_joint * q;
        const std::size_t k = s * joints + q;
        const double* xa = prepared_.order_centres.data() + k * PreparedQuery::kCentreWidth;
        double dot = 0.0, nb = 0.0;
        for (int v = 0; v < 4; ++v) {
          const double y = qb[v] + qb[4 + v];
          dot += xa[v] * y;
          nb += y * y;
        }
        work.key_dot[k] = dot;
        work.key_norm[k] = xa[4] * nb;
      }
    }
    centre_distances(work.key_dot.data(), work.key_norm.data(), static_cast<int>(count),
                     work.key_dot.data());
    for (std::size_t s = 0; s < query_segments; ++s) {
      double segment = 0.0;
      for (int q = 0; q < joints; ++q) segment += work.key_dot[s * joints + q];
      key += segment * prepared_.segment_sizes[s];
    }
    return key;
  }
  // The centres' squared distances first, their roots in one pass.
  const std::size_t count = query_segments * joints;
  work.key_dot.resize(count);
  for (std::size_t s = 0; s < query_segments; ++s) {
    const double* a = prepared_.segment_boxes.data() + per_segment * s;
    const double* b = matched(s);
    for (int q = 0; q < joints; ++q) {
      const double* qa = a + per_joint * q;
      const double* qb = b + per_joint * q;
      double sq = 0.0;
      for (int v = 0; v < 3; ++v) {
        const double x = 0.5 * (qa[v] + qa[3 + v] - qb[v] - qb[3 + v]);
        sq += x * x;
      }
      work.key_dot[s * joints + q] = sq;
    }
  }
  square_roots(work.key_dot.data(), static_cast<int>(count), work.key_dot.data());
  for (std::size_t s = 0; s < query_segments; ++s) {
    double segment = 0.0;
    for (int q = 0; q < joints; ++q) segment += work.key_dot[s * joints + q];
    key += segment * prepared_.segment_sizes[s];
  }
  return key;
}

std::vector<double> ClipEngine::bounds(int c) {
  Workspace work;
  const ClipView& clip = library_.clip(c);
  const BandGeometry& g = geometries_.at(clip.frame_count);
  std::vector<double> out;
  out.push_back(clip_box_bound_total(
                    prepared_, clip_box(clip, library_.summaries(c, options_.by), options_.by)) *
                scale_);
  out.push_back(segment_bound(c, g, work));
  envelope_bound(c, g, work, nullptr);
  out.push_back(bound_of(work.column_bound));
  if (options_.by == DtwCost::kAngular) {
    joint_cones(clip, g, library_cones(c, work, true), {}, work, nullptr);
  }
  out.push_back(bound_of(work.column_bound));  // positions: no cones, the envelope's
  prepared_values(clip, options_.by, work.prepared);
  bound_values(clip, work);
  TopK never(1);
  joint_minima(clip, g, work, &never);
  out.push_back(bound_of(work.column_bound));
  if (options_.by == DtwCost::kAngular) {
    cell_bound_minima(clip, g, work, nullptr);
    out.push_back(std::max(bound_of(work.column_bound), work.path_total * scale_));
    return out;
  }
  // The exact cells' column minima and monotone path (no threshold: `never`).
  Stage stage = kColumnMinima;
  fill_cells(c, g, work, &never, &stage);
  for (int j = 0; j < query_.frame_count; ++j) {
    work.column_bound[j] = std::max(work.column_bound[j], work.column_min[j] - cell_slack_);
  }
  out.push_back(std::max(bound_of(work.column_bound), work.path_total * scale_));
  return out;
}

void ClipEngine::keep_alignments() {
  keep_alignments_ = true;
  kept_alignments_.assign(library_.clips().size(), {});
}

std::vector<int> ClipEngine::alignment(int c) {
  if (keep_alignments_ && !kept_alignments_[c].empty()) return kept_alignments_[c];
  library_.features(c, options_.by);  // what the DTW reads, verified before it is read
  Workspace work;
  const BandGeometry& g = geometries_.at(library_.clip(c).frame_count);
  fill_cells(c, g, work, nullptr, nullptr);
  return run_dtw_on_cells(g, work).input_frame_of_target;
}

double ClipEngine::evaluate(int c, TopK& top, Workspace& work, Stage& out_stage, bool probe,
                            bool cone_sample) {
  const ClipView& clip = library_.clip(c);
  const BandGeometry& g = geometries_.at(clip.frame_count);
  double envelope = -1.0;
  if (prune_) {
    if (segment_bound(c, g, work) > top.threshold()) {
      out_stage = kSegmentBox;
      return kInf;
    }
    if (probe) {
      envelope_bound(c, g, work, nullptr);
      envelope = bound_of(work.column_bound);
      if (envelope > top.threshold()) {
        out_stage = kEnvelope;
        return kInf;
      }
    } else if (probe_.use_envelope() && !envelope_bound(c, g, work, &top)) {
      out_stage = kEnvelope;
      return kInf;
    }
    if (options_.by == DtwCost::kAngular && cone_gate_.use_cones()) {
      const std::span<const double> cones = library_cones(c, work, false);
      if (!cones.empty()) {
        const std::span<const float> kept =
            keep_float_cones_ ? library_.cones_as_floats(static_cast<std::size_t>(c))
                              : std::span<const float>();
        const bool pruned = !joint_cones(clip, g, cones, kept, work, &top);
        if (cone_sample) cone_gate_.record(pruned);
        if (pruned) {
          out_stage = kJointCones;
          return kInf;
        }
      }
    }
    // The stages before read only summaries (or verified the clip's data
    // where they computed one); from here on the clip's data is read.
    library_.features(c, options_.by);
    bound_values(clip, work);
    if (!joint_minima(clip, g, work, &top)) {
      out_stage = kJointMinima;
      return kInf;
    }
    if (options_.by == DtwCost::kAngular) {
      // The column minima of a lower bound of the cells (no acos, no exact
      // square root); the exact rows only for the clips that pass.
      if (!cell_bound_minima(clip, g, work, &top)) {
        out_stage = kColumnMinima;
        return kInf;
      }
      prepared_values(clip, options_.by, work.prepared);
      fill_cells(c, g, work, nullptr, nullptr);
    } else {
      prepared_values(clip, options_.by, work.prepared);
      if (!fill_cells(c, g, work, &top, &out_stage)) return kInf;
    }
  } else {
    library_.features(c, options_.by);  // what the DTW reads, verified before it is read
    prepared_values(clip, options_.by, work.prepared);
    fill_cells(c, g, work, nullptr, nullptr);
  }
  const DtwResult warp = run_dtw_on_cells(g, work);
  const double distance =
      options_.by == DtwCost::kAngular
          ? aligned_angular_distance(clip, prepared_.normalized, warp.input_frame_of_target,
                                     work.aligned)
          : aligned_position_distance(clip, prepared_.positions, warp.input_frame_of_target,
                                      work.aligned_positions);
  if (keep_alignments_) kept_alignments_[c] = warp.input_frame_of_target;
  if (probe && envelope >= 0.0) probe_.record(envelope, distance);
  return distance;
}

double ClipEngine::bound_of(const std::vector<double>& columns) const {
  double total = 0.0;
  for (double v : columns) total += v;
  return total * scale_;
}

}  // namespace motionsim::detail::clip_mode
