// Clip mode: exact top-k of whole library clips under DTW, with the bound
// cascade of docs/search.md, and the two-stage ranking.

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/distance/distance.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/search/search.h"
#include "search/band_cell_costs.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"
#include "warp/dtw_kernel.h"

namespace motionsim {
namespace detail {

PreparedQuery::PreparedQuery(const ClipView& query, DtwCost c)
    : cost(c),
      frames(query.frame_count),
      joints(query.joint_count),
      width(cost_width(c)),
      columns(c == DtwCost::kAngular ? query.rotations : query.positions, query.frame_count,
              query.joint_count, c),
      prepared(prepared_values(query, c)) {
  for (int s = 0; s < segment_count(frames); ++s) {
    const int first = s * kSegmentFrames;
    const int last = std::min(frames, first + kSegmentFrames) - 1;
    append_box(prepared.data(), first, last, joints, width, segment_boxes);
    segment_sizes.push_back(last - first + 1);
  }
  stride = (static_cast<std::size_t>(frames) + 7) / 8 * 8;
  component_major.assign(stride * joints * width, 0.0);
  for (int j = 0; j < frames; ++j) {
    for (int v = 0; v < joints * width; ++v) {
      component_major[static_cast<std::size_t>(v) * stride + j] =
          prepared[static_cast<std::size_t>(j) * joints * width + v];
    }
  }
  if (c == DtwCost::kAngular) {
    stride_f = (static_cast<std::size_t>(frames) + kJointBlock - 1) / kJointBlock * kJointBlock;
    component_major_f.assign(stride_f * joints * width, 0.0f);
    for (int v = 0; v < joints * width; ++v) {
      for (int j = 0; j < frames; ++j) {
        component_major_f[static_cast<std::size_t>(v) * stride_f + j] =
            static_cast<float>(component_major[static_cast<std::size_t>(v) * stride + j]);
      }
    }
  }
}

std::vector<double> clip_box(const ClipView& clip, const ClipSummaries& summaries, DtwCost cost) {
  const int width = cost_width(cost);
  const std::size_t size = static_cast<std::size_t>(clip.joint_count) * 2 * width;
  const std::span<const double> stored =
      stored_summary(cost == DtwCost::kAngular ? summaries.rot_box : summaries.pos_box, size);
  if (!stored.empty()) return {stored.begin(), stored.end()};
  std::vector<double> out;
  const std::vector<double> prepared = prepared_values(clip, cost);
  append_box(prepared.data(), 0, clip.frame_count - 1, clip.joint_count, width, out);
  return out;
}

std::span<const double> clip_box(const ClipView& clip, const ClipSummaries& summaries, DtwCost cost,
                                 std::vector<double>& scratch) {
  const std::size_t size = static_cast<std::size_t>(clip.joint_count) * 2 * cost_width(cost);
  const std::span<const double> stored =
      stored_summary(cost == DtwCost::kAngular ? summaries.rot_box : summaries.pos_box, size);
  if (!stored.empty()) return stored;
  scratch = clip_box(clip, summaries, cost);
  return scratch;
}

double clip_box_bound_total(const PreparedQuery& query, std::span<const double> box) {
  const std::size_t per_joint = 2 * static_cast<std::size_t>(query.width);
  const std::size_t per_segment = per_joint * query.joints;
  thread_local std::vector<double> scratch;
  if (query.cost == DtwCost::kAngular) {
    // Every segment's and joint's |dot| bound, then their angles in one pass.
    const std::size_t segments = query.segment_sizes.size();
    const std::size_t joints = static_cast<std::size_t>(query.joints);
    scratch.resize(segments * joints);
    for (std::size_t s = 0; s < segments; ++s) {
      for (std::size_t q = 0; q < joints; ++q) {
        scratch[s * joints + q] =
            box_box_dot(query.segment_boxes.data() + per_segment * s + per_joint * q,
                        box.data() + per_joint * q);
      }
    }
    angle_bounds(scratch.data(), static_cast<int>(segments * joints), scratch.data());
    double total = 0.0;
    for (std::size_t s = 0; s < segments; ++s) {
      double segment = 0.0;
      for (std::size_t q = 0; q < joints; ++q) segment += scratch[s * joints + q];
      total += segment * query.segment_sizes[s];
    }
    return total;
  }
  scratch.resize(static_cast<std::size_t>(query.joints));
  double total = 0.0;
  for (std::size_t s = 0; s < query.segment_sizes.size(); ++s) {
    const double segment =
        box_pairs_bound(query.segment_boxes.data() + per_segment * s, per_joint, box.data(),
                        per_joint, query.joints, query.cost, scratch.data());
    total += segment * query.segment_sizes[s];
  }
  return total;
}

double aligned_distance(const ClipView& library_clip, const ClipView& query,
                        std::span<const int> input_frame_of_target, DtwCost cost) {
  const int n = query.frame_count;
  const int joints = query.joint_count;
  const auto samples = static_cast<std::size_t>(n) * joints;
  if (cost == DtwCost::kAngular) {
    // As PairScorer: Motion::rotation(f, j).normalized() of both clips.
    std::vector<Eigen::Quaterniond> a(samples);
    std::vector<Eigen::Quaterniond> b(samples);
    for (int j = 0; j < n; ++j) {
      const int i = input_frame_of_target[j];
      for (int q = 0; q < joints; ++q) {
        const double* r = &library_clip.rotations[(static_cast<std::size_t>(i) * joints + q) * 4];
        const double* t = &query.rotations[(static_cast<std::size_t>(j) * joints + q) * 4];
        a[static_cast<std::size_t>(j) * joints + q] =
            Eigen::Quaterniond(r[0], r[1], r[2], r[3]).normalized();
        b[static_cast<std::size_t>(j) * joints + q] =
            Eigen::Quaterniond(t[0], t[1], t[2], t[3]).normalized();
      }
    }
    return angular_distance_total(a, b, joints) / (static_cast<double>(joints) * n);
  }
  std::vector<Eigen::Vector3d> a(samples);
  std::vector<Eigen::Vector3d> b(samples);
  for (int j = 0; j < n; ++j) {
    const int i = input_frame_of_target[j];
    for (int q = 0; q < joints; ++q) {
      const double* p = &library_clip.positions[(static_cast<std::size_t>(i) * joints + q) * 3];
      const double* t = &query.positions[(static_cast<std::size_t>(j) * joints + q) * 3];
      a[static_cast<std::size_t>(j) * joints + q] = Eigen::Vector3d(p[0], p[1], p[2]);
      b[static_cast<std::size_t>(j) * joints + q] = Eigen::Vector3d(t[0], t[1], t[2]);
    }
  }
  return position_distance_total(a, b, joints) / (static_cast<double>(joints) * n);
}

void check_search_inputs(const ClipView& query, std::span<const ClipView> library,
                         const SearchOptions& options) {
  if (options.k < 1) throw_usage("-k must be at least 1, got " + std::to_string(options.k));
  if (options.shortlist < 0)
    throw_usage("--shortlist must be at least 1, got " + std::to_string(options.shortlist));
  if (options.threads < 0)
    throw_usage("--threads must be at least 1, got " + std::to_string(options.threads));
  if (options.band && !(*options.band > 0.0)) {
    throw_usage("--band must be a positive fraction of the longer clip, got " +
                std::to_string(*options.band));
  }
  if (options.rerank && !options.rerank->is_correlation()) {
    throw_usage("--rerank needs a correlation metric (e.g. kendall-displacement), got " +
                options.rerank->name());
  }
  if (options.mode == SearchMode::kSubsequence && options.band) {
    throw_usage("--band applies to clip mode only, not to --subsequence");
  }
  if (options.mode == SearchMode::kSubsequence && options.rerank) {
    throw_usage("--rerank applies to clip mode only, not to --subsequence");
  }
  if (query.frame_count < 1)
    throw_incompatible("the query " + std::string(query.source_path) + " has no frames");
  if (query.joint_count < 1) throw_incompatible("the query has no joints to compare");
  const std::size_t samples = static_cast<std::size_t>(query.frame_count) * query.joint_count;
  if (query.rotations.size() != samples * 4 || query.positions.size() != samples * 3) {
    throw_usage("the query's feature arrays do not match its frame and joint counts");
  }
  for (std::size_t c = 0; c < library.size(); ++c) {
    const ClipView& clip = library[c];
    if (clip.joint_count != query.joint_count) {
      throw_incompatible("the query has " + std::to_string(query.joint_count) +
                         " joints, library clip " + std::string(clip.name) + " has " +
                         std::to_string(clip.joint_count));
    }
    for (int q = 0; q < query.joint_count; ++q) {
      if (q < static_cast<int>(clip.joint_labels.size()) &&
          q < static_cast<int>(query.joint_labels.size()) &&
          clip.joint_labels[q] != query.joint_labels[q]) {
        throw_incompatible("joint " + std::to_string(q + 1) + " of the query is " +
                           query.joint_labels[q] + ", of library clip " + std::string(clip.name) +
                           " " + clip.joint_labels[q]);
      }
    }
    const std::size_t clip_samples = static_cast<std::size_t>(clip.frame_count) * clip.joint_count;
    if (clip.frame_count < 1 || clip.rotations.size() != clip_samples * 4 ||
        clip.positions.size() != clip_samples * 3) {
      throw_usage("library clip " + std::string(clip.name) +
                  " has feature arrays of the wrong size");
    }
  }
}

void run_in_arena(int threads, const std::function<void()>& body) {
  // More threads than cores only oversubscribes (and makes TBB warn); the
  // results do not depend on the count.
  const int cores = tbb::info::default_concurrency();
  tbb::task_arena arena(threads > 0 ? std::min(threads, cores) : tbb::task_arena::automatic);
  arena.execute(body);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Where the band lets each query frame meet the library clip, for one
// library length: rows W(j) = [row_lo[j], row_hi[j]].
struct BandGeometry {
  bool usable = false;
  DtwBand band;
  std::vector<int> row_lo, row_hi;
  // Library segments covering W(j), and groups of consecutive query frames
  // with the same segment range.
  std::vector<int> seg_lo, seg_hi;
  // Library segments covering the windows of each query segment's frames.
  std::vector<int> qseg_lo, qseg_hi;
};

BandGeometry make_geometry(int m, int n, std::optional<double> band) {
  BandGeometry g;
  try {
    g.band = make_dtw_band(m, n, band, DtwOptions{}.max_cells);
  } catch (const Error&) {
    return g;  // no path inside the band, or too many cells: the clip is skipped
  }
  g.usable = true;
  // The band's row ends never decrease and every column is in some row (the
  // band connects (0, 0) to (m-1, n-1)), so column j's rows are an interval:
  // from the first row whose hi reaches j to the last row whose lo is at
  // most j. Two pointers, O(m + n) instead of a pass over every cell.
  g.row_lo.assign(n, m);
  g.row_hi.assign(n, -1);
  int first_row = 0;
  int last_row = 0;
  for (int j = 0; j < n; ++j) {
    while (first_row < m && g.band.hi[first_row] < j) ++first_row;
    while (last_row + 1 < m && g.band.lo[last_row + 1] <= j) ++last_row;
    g.row_lo[j] = first_row;
    g.row_hi[j] = last_row;
  }
  g.seg_lo.resize(n);
  g.seg_hi.resize(n);
  for (int j = 0; j < n; ++j) {
    g.seg_lo[j] = g.row_lo[j] / kSegmentFrames;
    g.seg_hi[j] = g.row_hi[j] / kSegmentFrames;
  }
  for (int s = 0; s < segment_count(n); ++s) {
    const int first = s * kSegmentFrames;
    const int last = std::min(n, first + kSegmentFrames) - 1;
    int lo = m;
    int hi = 0;
    for (int j = first; j <= last; ++j) {
      lo = std::min(lo, g.seg_lo[j]);
      hi = std::max(hi, g.seg_hi[j]);
    }
    g.qseg_lo.push_back(lo);
    g.qseg_hi.push_back(hi);
  }
  return g;
}

// Per-thread scratch, reused from candidate to candidate.
struct Workspace {
  std::vector<double> prepared, bound_values, cells, column_min, column_bound, suffix, box,
      segments, segments_first, joint_best, u, block_best;
  std::vector<float> bound_values_f;
};

struct Ranked {
  double distance;
  int clip;
};
bool ranks_before(const Ranked& a, const Ranked& b) {
  return a.distance < b.distance || (a.distance == b.distance && a.clip < b.clip);
}

// The best `capacity` (distance, clip) pairs seen, and the threshold they set.
class TopK {
 public:
  explicit TopK(std::size_t capacity) : capacity_(capacity) {}
  void offer(double distance, int clip) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Ranked entry{distance, clip};
    if (entries_.size() == capacity_ && !ranks_before(entry, entries_.back())) return;
    entries_.insert(std::upper_bound(entries_.begin(), entries_.end(), entry, ranks_before), entry);
    if (entries_.size() > capacity_) entries_.pop_back();
    if (entries_.size() == capacity_) threshold_.lower_to(entries_.back().distance);
  }
  // A candidate whose distance is certainly above this cannot enter.
  double threshold() const { return threshold_.get(); }
  std::vector<Ranked> sorted() const { return entries_; }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::vector<Ranked> entries_;
  SharedThreshold threshold_;
};

// Whether stage 3 pays, decided by the data. On real captures the box
// bounds are a few percent of the distance (a box of quaternion components
// over a warping window of half a second or more holds nearly every
// direction), so the envelope stage costs a pass over every query frame and
// prunes what stage 4 prunes more cheaply (it abandons after a block);
// on libraries of very different movements it is tight. The first kProbes
// candidates met (the nearest by the ordering key) compute it whole, and
// once kProbes of them have their distance, stage 3 stays on only when its
// bound averaged at least kEnvelopeWorth of the distance. Any subset of
// valid bounds gives the same result: this only decides speed.
inline constexpr std::size_t kProbes = 8;
inline constexpr double kEnvelopeWorth = 0.25;
class EnvelopeProbe {
 public:
  bool use_envelope() const { return use_.load(std::memory_order_relaxed); }
  void record(double bound, double distance) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (seen_ >= kProbes) return;
    ratio_sum_ += distance > 0.0 ? std::min(1.0, bound / distance) : 1.0;
    if (++seen_ == kProbes) use_.store(ratio_sum_ / kProbes >= kEnvelopeWorth);
  }

 private:
  std::mutex mutex_;
  std::size_t seen_ = 0;
  double ratio_sum_ = 0.0;
  std::atomic<bool> use_{true};
};

enum Stage { kClipBox, kSegmentBox, kEnvelope, kJointMinima, kColumnMinima, kStageCount };
constexpr const char* kStageNames[kStageCount] = {"clip_box", "segment_box", "envelope",
                                                  "joint_minima", "column_minima"};

class ClipEngine {
 public:
  ClipEngine(const ClipView& query, const SearchLibrary& library, const SearchOptions& options)
      : query_(query), library_(library), options_(options), prepared_(query, options.by) {
    // One band geometry per distinct library length (real libraries have
    // hundreds), built in parallel in the caller's arena.
    std::vector<int> lengths;
    for (const ClipView& clip : library.clips()) lengths.push_back(clip.frame_count);
    std::sort(lengths.begin(), lengths.end());
    lengths.erase(std::unique(lengths.begin(), lengths.end()), lengths.end());
    std::vector<BandGeometry> built(lengths.size());
    tbb::parallel_for(std::size_t{0}, lengths.size(), [&](std::size_t l) {
      built[l] = make_geometry(lengths[l], query.frame_count, options.band);
    });
    for (std::size_t l = 0; l < lengths.size(); ++l)
      geometry_.emplace(lengths[l], std::move(built[l]));
    const int joints = query.joint_count;
    scale_ = (1.0 - kRelativeSlack) / (static_cast<double>(joints) * query.frame_count);
    cell_slack_ = options.by == DtwCost::kAngular ? joints * kAngularCellSlack : 0.0;
  }

  // The exact top `capacity` (distance order) over the candidates.
  std::vector<Ranked> run(std::size_t capacity, SearchStats& stats) {
    std::vector<int> candidates;
    std::vector<bool> excluded(library_.size(), false);
    for (int e : options_.exclude) {
      if (e >= 0 && e < static_cast<int>(library_.size())) excluded[e] = true;
    }
    for (int c = 0; c < static_cast<int>(library_.size()); ++c) {
      if (excluded[c]) continue;
      if (!geometry_.at(library_.clip(c).frame_count).usable) {
        ++stats.skipped;
        continue;
      }
      candidates.push_back(c);
    }
    stats.candidates = static_cast<std::int64_t>(candidates.size());
    TopK top(capacity);
    std::vector<double> first_bound(candidates.size(), 0.0);
    std::atomic<std::int64_t> pruned[kStageCount] = {};
    std::atomic<std::int64_t> computed{0};
    tbb::enumerable_thread_specific<Workspace> workspaces;

    std::vector<double> order_key(candidates.size(), 0.0);
    run_in_arena(options_.threads, [&] {
      if (options_.prune) {
        tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
          const int c = candidates[k];
          thread_local std::vector<double> scratch;
          first_bound[k] =
              clip_box_bound_total(prepared_, clip_box(library_.clip(c), library_.summaries(c),
                                                       options_.by, scratch)) *
              scale_;
          order_key[k] = ordering_key(c, workspaces.local());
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
        Workspace& work = workspaces.local();
        for (;;) {
          const std::size_t r = next.fetch_add(1, std::memory_order_relaxed);
          if (r >= order.size()) break;
          const std::size_t k = order[r];
          const int c = candidates[k];
          if (options_.prune && first_bound[k] > top.threshold()) {
            ++pruned[kClipBox];
            continue;
          }
          Stage stage = kStageCount;
          const double distance = evaluate(c, top, work, stage, r < kProbes);
          if (stage != kStageCount) {
            ++pruned[stage];
            continue;
          }
          ++computed;
          top.offer(distance, c);
        }
      });
    });
    for (int s = 0; s < kStageCount; ++s)
      stats.pruned.push_back({kStageNames[s], pruned[s].load()});
    stats.dtw_computed = computed.load();
    return top.sorted();
  }

  // The order in which candidates are met: the lock-step distance between
  // the centres of the query's segment boxes and those of the library
  // clip's segments at the same relative time (1 - |dot| of the normalized
  // centres per joint, or the centres' distance), weighted by segment size.
  // The box bounds are near zero for real captures (a box of quaternion
  // components over half a second of motion holds almost every direction a
  // query frame points to), so their order is close to arbitrary there; the
  // centres follow the motion. Reads only the segment boxes.
  double ordering_key(int c, Workspace& work) {
    const int width = prepared_.width;
    const int joints = prepared_.joints;
    const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
    const std::size_t per_segment = per_joint * joints;
    const std::span<const double> stored = library_segments(c, work);
    const auto library_segments_n = static_cast<std::ptrdiff_t>(stored.size() / per_segment);
    const std::size_t query_segments = prepared_.segment_sizes.size();
    const bool angular = options_.by == DtwCost::kAngular;
    double key = 0.0;
    for (std::size_t s = 0; s < query_segments; ++s) {
      const auto t = std::min<std::ptrdiff_t>(
          library_segments_n - 1,
          static_cast<std::ptrdiff_t>((2 * s + 1) * library_segments_n / (2 * query_segments)));
      const double* a = prepared_.segment_boxes.data() + per_segment * s;
      const double* b = stored.data() + per_segment * static_cast<std::size_t>(t);
      double segment = 0.0;
      for (int q = 0; q < joints; ++q) {
        const double* qa = a + per_joint * q;
        const double* qb = b + per_joint * q;
        if (angular) {
          double dot = 0.0, na = 0.0, nb = 0.0;
          for (int v = 0; v < 4; ++v) {
            const double x = qa[v] + qa[4 + v];
            const double y = qb[v] + qb[4 + v];
            dot += x * y;
            na += x * x;
            nb += y * y;
          }
          const double norm = std::sqrt(na * nb);
          segment += norm > 0.0 ? 1.0 - std::abs(dot) / norm : 1.0;
        } else {
          double sq = 0.0;
          for (int v = 0; v < 3; ++v) {
            const double x = 0.5 * (qa[v] + qa[3 + v] - qb[v] - qb[3 + v]);
            sq += x * x;
          }
          segment += std::sqrt(sq);
        }
      }
      key += segment * prepared_.segment_sizes[s];
    }
    return key;
  }

  // Every bound of the cascade for clip c, unabandoned, in distance units.
  std::vector<double> bounds(int c) {
    Workspace work;
    const ClipView& clip = library_.clip(c);
    const BandGeometry& g = geometry_.at(clip.frame_count);
    std::vector<double> out;
    out.push_back(
        clip_box_bound_total(prepared_, clip_box(clip, library_.summaries(c), options_.by)) *
        scale_);
    out.push_back(segment_bound(c, g, work));
    envelope_bound(c, g, work, nullptr);
    out.push_back(bound_of(work.column_bound));
    work.prepared = prepared_values(clip, options_.by);
    bound_values(clip, work);
    TopK never(1);
    joint_minima(clip, g, work, &never);
    out.push_back(bound_of(work.column_bound));
    if (options_.by == DtwCost::kAngular) {
      cell_bound_minima(clip, g, work, nullptr);
      out.push_back(bound_of(work.column_bound));
      return out;
    }
    fill_cells(c, g, work, nullptr, nullptr);
    std::vector<double> column_min(query_.frame_count, kInf);
    for (int i = 0; i < clip.frame_count; ++i) {
      for (int j = g.band.lo[i]; j <= g.band.hi[i]; ++j) {
        column_min[j] = std::min(column_min[j], work.cells[g.band.offset[i] + (j - g.band.lo[i])]);
      }
    }
    for (int j = 0; j < query_.frame_count; ++j) {
      work.column_bound[j] = std::max(work.column_bound[j], column_min[j] - cell_slack_);
    }
    out.push_back(bound_of(work.column_bound));
    return out;
  }

  // The first library frame matched to each query frame (full DTW of one clip).
  std::vector<int> alignment(int c) {
    library_.features(c);  // verified before its data is read
    Workspace work;
    const BandGeometry& g = geometry_.at(library_.clip(c).frame_count);
    fill_cells(c, g, work, nullptr, nullptr);
    return run_dtw_on_cells(g, work).input_frame_of_target;
  }

 private:
  // The distance of clip c, or +inf with `out_stage` set to the bound that pruned it.
  // `probe`: one of the first candidates met; its envelope bound is
  // computed whole and compared with its distance (see EnvelopeProbe).
  __attribute__((noinline)) double evaluate(int c, TopK& top, Workspace& work, Stage& out_stage,
                                            bool probe = false) {
    const ClipView& clip = library_.clip(c);
    const BandGeometry& g = geometry_.at(clip.frame_count);
    library_.features(c);  // verified before its data is read
    double envelope = -1.0;
    if (options_.prune) {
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
        work.prepared = prepared_values(clip, options_.by);
        fill_cells(c, g, work, nullptr, nullptr);
      } else {
        work.prepared = prepared_values(clip, options_.by);
        if (!fill_cells(c, g, work, &top, &out_stage)) return kInf;
      }
    } else {
      work.prepared = prepared_values(clip, options_.by);
      fill_cells(c, g, work, nullptr, nullptr);
    }
    const DtwResult warp = run_dtw_on_cells(g, work);
    const double distance = aligned_distance(clip, query_, warp.input_frame_of_target, options_.by);
    if (probe && envelope >= 0.0) probe_.record(envelope, distance);
    return distance;
  }

  double bound_of(const std::vector<double>& columns) const {
    double total = 0.0;
    for (double v : columns) total += v;
    return total * scale_;
  }

  // Stage 2: per query segment (16 frames), its box against the library's
  // segment boxes merged over the segment's whole warping window.
  __attribute__((noinline)) double segment_bound(int c, const BandGeometry& g, Workspace& work) {
    const int width = prepared_.width;
    const int joints = prepared_.joints;
    const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
    const std::size_t per_segment = per_joint * joints;
    const std::span<const double> stored = library_segments(c, work);
    work.column_bound.assign(query_.frame_count, 0.0);
    work.box.resize(per_segment);
    if (work.u.size() < static_cast<std::size_t>(joints))
      work.u.resize(static_cast<std::size_t>(joints));
    double total = 0.0;
    const std::size_t segments = prepared_.segment_sizes.size();
    if (options_.by == DtwCost::kAngular) {
      // Every segment's and joint's |dot| bound, then their angles in one pass.
      work.u.resize(segments * joints);
      for (std::size_t s = 0; s < segments; ++s) {
        merge_boxes(stored.data(), g.qseg_lo[s], g.qseg_hi[s], joints, width, work.box.data());
        for (int q = 0; q < joints; ++q) {
          work.u[s * joints + q] =
              box_box_dot(prepared_.segment_boxes.data() + per_segment * s + per_joint * q,
                          work.box.data() + per_joint * q);
        }
      }
      angle_bounds(work.u.data(), static_cast<int>(segments * joints), work.u.data());
      for (std::size_t s = 0; s < segments; ++s) {
        double segment = 0.0;
        for (int q = 0; q < joints; ++q) segment += work.u[s * joints + q];
        set_segment_columns(s, segment, work);
        total += segment * prepared_.segment_sizes[s];
      }
      return total * scale_;
    }
    for (std::size_t s = 0; s < segments; ++s) {
      merge_boxes(stored.data(), g.qseg_lo[s], g.qseg_hi[s], joints, width, work.box.data());
      const double segment =
          box_pairs_bound(prepared_.segment_boxes.data() + per_segment * s, per_joint,
                          work.box.data(), per_joint, joints, options_.by, work.u.data());
      set_segment_columns(s, segment, work);
      total += segment * prepared_.segment_sizes[s];
    }
    return total * scale_;
  }

  // Stage 2's term of segment s is a bound of each of its columns' terms.
  void set_segment_columns(std::size_t s, double value, Workspace& work) const {
    const int first = static_cast<int>(s) * kSegmentFrames;
    const int last = std::min(query_.frame_count, first + kSegmentFrames);
    for (int j = first; j < last; ++j) work.column_bound[j] = value;
  }

  // Stage 3: per query frame, the envelope of the library clip over its
  // warping window W(j), coarsened to the 16-frame segments W(j) touches;
  // query frame 0 is always matched first to library frame 0 (the path starts
  // at (0, 0)), so its term is that cell itself. Each column keeps the
  // larger of this and stage 2's term. With `top`, the columns are bounded a
  // block at a time and the clip abandoned as soon as the closed columns
  // plus stage 2's terms of the others exceed the threshold (most clips a
  // search meets are far, and leave after a block or two). Returns false
  // when abandoned.
  __attribute__((noinline)) bool envelope_bound(int c, const BandGeometry& g, Workspace& work,
                                                TopK* top) {
    const ClipView& clip = library_.clip(c);
    const int width = prepared_.width;
    const int joints = prepared_.joints;
    const int n = query_.frame_count;
    const std::size_t per_joint = 2 * static_cast<std::size_t>(width);
    const std::size_t per_segment = per_joint * joints;
    const std::span<const double> stored = library_segments(c, work);
    work.box.resize(per_segment);
    const bool angular = options_.by == DtwCost::kAngular;
    constexpr int kBlock = 32;
    if (angular) work.u.resize(static_cast<std::size_t>(kBlock) * joints);
    // Column 0's exact cell first.
    std::vector<double>& first = work.segments_first;
    first.resize(static_cast<std::size_t>(width) * joints);
    const double* values = (angular ? clip.rotations : clip.positions).data();
    prepare_cost_input(values, joints, options_.by, first.data());
    double cell = 0.0;
    prepared_.columns.fill_row(first.data(), 0, 0, &cell);
    const double cell0 = cell - cell_slack_;
    work.suffix.assign(n + 1, 0.0);
    for (int j = n - 1; j >= 0; --j) work.suffix[j] = work.suffix[j + 1] + work.column_bound[j];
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
        const double* value =
            prepared_.prepared.data() + static_cast<std::size_t>(j) * joints * width;
        if (!angular) {
          double& bound = work.column_bound[j];
          bound = std::max(bound, joints_box_bound(value, work.box.data(), joints, options_.by));
          continue;
        }
        for (int q = 0; q < joints; ++q) {
          work.u[static_cast<std::size_t>(k) * joints + q] =
              dot_box_bound(value + 4 * q, work.box.data() + 8 * q);
        }
      }
      if (angular) {
        angle_bounds(work.u.data(), count * joints, work.u.data());
        for (int k = 0; k < count; ++k) {
          double sum = 0.0;
          for (int q = 0; q < joints; ++q) sum += work.u[static_cast<std::size_t>(k) * joints + q];
          double& bound = work.column_bound[j0 + k];
          bound = std::max(bound, sum);
        }
      }
      if (j0 == 0) work.column_bound[0] = std::max(work.column_bound[0], cell0);
      for (int k = 0; k < count; ++k) closed += work.column_bound[j0 + k];
      if (top && (closed + work.suffix[j0 + count]) * scale_ > top->threshold()) return false;
    }
    return true;
  }

  // The clip's stored 16-frame segment boxes, or computed into the workspace.
  std::span<const double> library_segments(int c, Workspace& work) {
    const ClipView& clip = library_.clip(c);
    const int width = prepared_.width;
    const int joints = prepared_.joints;
    const std::size_t per_segment = 2 * static_cast<std::size_t>(width) * joints;
    const int segments = segment_count(clip.frame_count);
    std::span<const double> stored =
        stored_summary(options_.by == DtwCost::kAngular ? library_.summaries(c).rot_seg
                                                        : library_.summaries(c).pos_seg,
                       per_segment * segments);
    if (!stored.empty()) return stored;
    const std::vector<double> prepared = prepared_values(clip, options_.by);
    work.segments.clear();
    for (int s = 0; s < segments; ++s) {
      const int first = s * kSegmentFrames;
      append_box(prepared.data(), first, std::min(clip.frame_count, first + kSegmentFrames) - 1,
                 joints, width, work.segments);
    }
    return work.segments;
  }

  // The clip's values for the per-joint stage (fast normalization).
  void bound_values(const ClipView& clip, Workspace& work) const {
    const std::size_t samples = static_cast<std::size_t>(clip.frame_count) * clip.joint_count;
    if (options_.by == DtwCost::kAngular) {
      work.bound_values.resize(samples * 4);
      normalize_for_bounds(clip.rotations.data(), samples, work.bound_values.data());
    } else {
      work.bound_values.assign(clip.positions.begin(), clip.positions.end());
    }
  }

  // Stage 4: per joint, the best match within each query frame's window
  // (max |dot| or min squared distance over W(j), no acos per cell): each
  // joint may take its best at a different library frame, so the sum over
  // joints is a lower bound of the column minimum. Columns close as the rows
  // pass them; abandons like stage 5.
  __attribute__((noinline)) bool joint_minima(const ClipView& clip, const BandGeometry& g,
                                              Workspace& work, TopK* top) {
    if (options_.by == DtwCost::kAngular) return joint_minima_angular(clip, g, work, top);
    const int n = query_.frame_count;
    const int joints = prepared_.joints;
    const int components = prepared_.width * joints;
    const std::size_t stride = prepared_.stride;
    const double start = options_.by == DtwCost::kAngular ? 0.0 : kInf;
    work.joint_best.assign(stride * joints, start);
    work.suffix.assign(n + 1, 0.0);
    for (int j = n - 1; j >= 0; --j) work.suffix[j] = work.suffix[j + 1] + work.column_bound[j];
    double closed = 0.0;
    int next_column = 0;  // first column not yet closed
    int pending = 0;      // first closed column not yet bounded
    const bool angular = options_.by == DtwCost::kAngular;
    constexpr int kBatch = 16;  // columns bounded together (one vectorized acos pass)
    work.u.resize(static_cast<std::size_t>(kBatch + 1) * joints);
    for (int i = 0; i < clip.frame_count; ++i) {
      joint_best_row(work.bound_values.data() + static_cast<std::size_t>(i) * components,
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

  // Stage 4, angular: the per-joint maxima of |dot| in single precision
  // (joint_best_block), a block of kJointBlock query columns at a time, each
  // raised by kFloatDotSlack before its angle; abandons after each block.
  __attribute__((noinline)) bool joint_minima_angular(const ClipView& /*clip*/,
                                                      const BandGeometry& g, Workspace& work,
                                                      TopK* top) {
    const int n = query_.frame_count;
    const int joints = prepared_.joints;
    work.bound_values_f.resize(work.bound_values.size());
    for (std::size_t k = 0; k < work.bound_values.size(); ++k) {
      work.bound_values_f[k] = static_cast<float>(work.bound_values[k]);
    }
    work.suffix.assign(n + 1, 0.0);
    for (int j = n - 1; j >= 0; --j) work.suffix[j] = work.suffix[j + 1] + work.column_bound[j];
    work.block_best.resize(static_cast<std::size_t>(joints) * kJointBlock);
    work.u.resize(static_cast<std::size_t>(joints) * kJointBlock);
    double closed = 0.0;
    for (int j0 = 0; j0 < n; j0 += kJointBlock) {
      const int count = std::min(kJointBlock, n - j0);
      joint_best_block(work.bound_values_f.data(), joints, prepared_.component_major_f.data(),
                       prepared_.stride_f, j0, count, g.row_lo[j0], g.row_hi[j0 + count - 1],
                       g.band.lo.data(), g.band.hi.data(), work.block_best.data());
      for (int k = 0; k < count; ++k) {
        for (int q = 0; q < joints; ++q) {
          work.u[static_cast<std::size_t>(k) * joints + q] =
              work.block_best[static_cast<std::size_t>(q) * kJointBlock + k] + kFloatDotSlack;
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
      if (top && (closed + work.suffix[j0 + count]) * scale_ > top->threshold()) return false;
    }
    return true;
  }

  // Stage 5, angular: per query frame, the minimum over its window of
  // angular_cell_bound_row's lower bound of the cell's score terms, closing
  // columns and abandoning (with `top`) as fill_cells does.
  __attribute__((noinline)) bool cell_bound_minima(const ClipView& clip, const BandGeometry& g,
                                                   Workspace& work, TopK* top) {
    const int n = query_.frame_count;
    const int joints = prepared_.joints;
    const std::size_t components = static_cast<std::size_t>(prepared_.width) * joints;
    work.column_min.assign(n, kInf);
    work.suffix.assign(n + 1, 0.0);
    for (int j = n - 1; j >= 0; --j) work.suffix[j] = work.suffix[j + 1] + work.column_bound[j];
    double closed = 0.0;
    int next_column = 0;
    for (int i = 0; i < clip.frame_count; ++i) {
      angular_cell_bound_row(work.bound_values.data() + static_cast<std::size_t>(i) * components,
                             prepared_.component_major.data(), prepared_.stride, joints,
                             g.band.lo[i], g.band.hi[i], work.column_min.data());
      const int before = next_column;
      while (next_column < n && g.row_hi[next_column] <= i) {
        double& bound = work.column_bound[next_column];
        bound = std::max(bound, work.column_min[next_column]);
        closed += bound;
        ++next_column;
      }
      if (top && next_column != before &&
          (closed + work.suffix[next_column]) * scale_ > top->threshold()) {
        return false;
      }
    }
    return true;
  }

  // Stage 5 (with `top`): the band's costs row by row, each query frame's
  // minimum over its window once final, abandoning when the minima so far
  // plus the bounds of the columns still open exceed the threshold. Without
  // `top`, just the costs. Returns false when abandoned.
  __attribute__((noinline)) bool fill_cells(int c, const BandGeometry& g, Workspace& work,
                                            TopK* top, Stage* out_stage) {
    const ClipView& clip = library_.clip(c);
    const int n = query_.frame_count;
    const int components = prepared_.width * prepared_.joints;
    if (work.prepared.empty()) work.prepared = prepared_values(clip, options_.by);
    work.cells.resize(static_cast<std::size_t>(g.band.cells));
    if (top) {
      work.column_min.assign(n, kInf);
      work.suffix.assign(n + 1, 0.0);
      for (int j = n - 1; j >= 0; --j) work.suffix[j] = work.suffix[j + 1] + work.column_bound[j];
    }
    double closed = 0.0;  // sum of the final column terms so far
    int next_column = 0;  // first column not yet final
    for (int i = 0; i < clip.frame_count; ++i) {
      double* row = work.cells.data() + g.band.offset[i];
      prepared_.columns.fill_row(work.prepared.data() + static_cast<std::size_t>(i) * components,
                                 g.band.lo[i], g.band.hi[i], row);
      if (!top) continue;
      for (int j = g.band.lo[i]; j <= g.band.hi[i]; ++j) {
        work.column_min[j] = std::min(work.column_min[j], row[j - g.band.lo[i]]);
      }
      const int before = next_column;
      while (next_column < n && g.row_hi[next_column] <= i) {
        closed +=
            std::max(work.column_bound[next_column], work.column_min[next_column] - cell_slack_);
        ++next_column;
      }
      if (next_column != before &&
          (closed + work.suffix[next_column]) * scale_ > top->threshold()) {
        *out_stage = kColumnMinima;
        return false;
      }
    }
    return true;
  }

  DtwResult run_dtw_on_cells(const BandGeometry& g, const Workspace& work) const {
    return run_dtw(g.band, BandCellCosts(g.band, work.cells.data()));
  }

  const ClipView& query_;
  const SearchLibrary& library_;
  const SearchOptions& options_;
  PreparedQuery prepared_;
  std::map<int, BandGeometry> geometry_;
  double scale_ = 0.0;
  double cell_slack_ = 0.0;
  EnvelopeProbe probe_;
};

JointPairing flat_pairing(const ClipView& clip) {
  JointPairing pairing;
  for (int q = 0; q < clip.joint_count; ++q) {
    pairing.names.push_back(q < static_cast<int>(clip.joint_labels.size())
                                ? clip.joint_labels[q]
                                : "joint" + std::to_string(q));
    pairing.a.push_back(q + 1);
    pairing.b.push_back(q + 1);
  }
  return pairing;
}

void check_euler(const ClipView& clip, const Metric& metric) {
  if (metric.parameterisation() == Parameterisation::kEuler && !clip.has_euler()) {
    throw_incompatible(std::string(clip.source_path.empty() ? clip.name : clip.source_path) +
                       ": --rerank " + metric.name() +
                       " needs authored Euler angles, which this clip does not have");
  }
}

double correlation_of(const ClipView& library_clip, std::span<const int> alignment,
                      const Motion& query_motion, const ClipView& query, const Metric& metric) {
  check_euler(library_clip, metric);
  const Motion aligned = aligned_clip_motion(library_clip, alignment, query.fps);
  PairScorer scorer(aligned, query_motion, flat_pairing(query));
  return scorer.score(metric).score;
}

}  // namespace
}  // namespace detail

std::string_view search_mode_name(SearchMode mode) {
  return mode == SearchMode::kSubsequence ? "subsequence" : "clip";
}

SearchResult search_library(const ClipView& query, std::span<const ClipView> library,
                            const SearchOptions& options) {
  return search_library(query, SearchLibrary(library), options);
}

SearchResult search_library(const ClipView& query, const SearchLibrary& library,
                            const SearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  detail::check_search_inputs(query, library.clips(), options);
  SearchResult result;
  if (options.mode == SearchMode::kSubsequence) {
    result = detail::search_subsequences(query, library, options);
  } else {
    if (options.rerank) detail::check_euler(query, *options.rerank);
    const std::size_t capacity = static_cast<std::size_t>(
        options.rerank ? (options.shortlist > 0 ? options.shortlist : 5 * options.k) : options.k);
    std::optional<detail::ClipEngine> engine;
    std::vector<detail::Ranked> ranked;
    detail::run_in_arena(options.threads, [&] { engine.emplace(query, library, options); });
    ranked = engine->run(capacity, result.stats);
    for (const detail::Ranked& r : ranked) {
      result.matches.push_back(
          {r.clip, 0, library.clip(r.clip).frame_count - 1, r.distance, std::nullopt});
    }
    if (options.rerank) {
      const Motion query_motion = clip_motion(query);
      std::vector<double> scores(result.matches.size());
      detail::run_in_arena(options.threads, [&] {
        tbb::parallel_for(std::size_t{0}, result.matches.size(), [&](std::size_t r) {
          const int c = result.matches[r].clip;
          scores[r] = detail::correlation_of(library.features(c), engine->alignment(c),
                                             query_motion, query, *options.rerank);
        });
      });
      for (std::size_t r = 0; r < scores.size(); ++r) result.matches[r].score = scores[r];
      // Higher correlation first; NaN last; ties keep the distance order.
      std::stable_sort(result.matches.begin(), result.matches.end(),
                       [](const SearchMatch& a, const SearchMatch& b) {
                         const double x = *a.score;
                         const double y = *b.score;
                         if (std::isnan(y)) return !std::isnan(x);
                         return x > y;
                       });
    }
    if (result.matches.size() > static_cast<std::size_t>(options.k))
      result.matches.resize(options.k);
  }
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace detail {
std::vector<double> clip_mode_bounds(const ClipView& query, const ClipView& library_clip,
                                     DtwCost by, std::optional<double> band,
                                     const ClipSummaries& summaries) {
  SearchOptions options;
  options.by = by;
  options.band = band;
  const ClipView clips[] = {library_clip};
  const ClipSummaries stored[] = {summaries};
  const SearchLibrary library(clips, stored);
  ClipEngine engine(query, library, options);
  return engine.bounds(0);
}
}  // namespace detail

double clip_distance(const ClipView& library_clip, const ClipView& query, DtwCost by,
                     std::optional<double> band) {
  const detail::DtwBand geometry = detail::make_dtw_band(
      library_clip.frame_count, query.frame_count, band, DtwOptions{}.max_cells);
  const detail::DtwTargetColumns columns(
      by == DtwCost::kAngular ? query.rotations : query.positions, query.frame_count,
      query.joint_count, by);
  const std::vector<double> prepared = detail::prepared_values(library_clip, by);
  const std::vector<double> cells = detail::band_cells(geometry, columns, prepared);
  const DtwResult warp = detail::run_dtw(geometry, detail::BandCellCosts(geometry, cells.data()));
  return detail::aligned_distance(library_clip, query, warp.input_frame_of_target, by);
}

double rerank_score(const ClipView& library_clip, const ClipView& query, const Metric& metric,
                    DtwCost by, std::optional<double> band) {
  if (!metric.is_correlation())
    throw_usage("a rerank metric must be a correlation, got " + metric.name());
  detail::check_euler(query, metric);
  const detail::DtwBand geometry = detail::make_dtw_band(
      library_clip.frame_count, query.frame_count, band, DtwOptions{}.max_cells);
  const detail::DtwTargetColumns columns(
      by == DtwCost::kAngular ? query.rotations : query.positions, query.frame_count,
      query.joint_count, by);
  const std::vector<double> prepared = detail::prepared_values(library_clip, by);
  const std::vector<double> cells = detail::band_cells(geometry, columns, prepared);
  const DtwResult warp = detail::run_dtw(geometry, detail::BandCellCosts(geometry, cells.data()));
  const Motion query_motion = clip_motion(query);
  return detail::correlation_of(library_clip, warp.input_frame_of_target, query_motion, query,
                                metric);
}

}  // namespace motionsim
