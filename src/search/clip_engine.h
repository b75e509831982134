#pragma once
// Clip mode's engine (docs/search.md, "Clip mode"): the bound cascade over
// the candidates, in the order of a cheap estimate of their distance, with
// a threshold shared by the threads. clip_engine.cpp runs it, clip_stages.cpp
// holds the stages.

#include <atomic>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "motionsim/search/search.h"
#include "motionsim/search/search_library.h"
#include "search/band_geometries.h"
#include "search/search_engine.h"
#include "warp/dtw_band.h"

namespace motionsim::detail::clip_mode {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Per-thread scratch, reused from candidate to candidate and from query to
// query (thread_workspace): nothing in it belongs to one query, each stage
// sizes or resets what it reads.
struct Workspace {
  std::vector<double> prepared, bound_values, cells, column_min, column_bound, suffix, box,
      segments, segments_first, joint_best, u, block_best, row, path, cones;
  std::vector<float> bound_values_f, cones_f;
  std::vector<double> key_dot, key_norm;           // ordering_key's per segment and joint
  std::vector<Eigen::Quaterniond> aligned;         // the DTW's library side of aligned_distance
  std::vector<Eigen::Vector3d> aligned_positions;  // the same, positions
  // Angular: the library frames [0, bound_rows) of bound_values (and
  // bound_values_f) are normalized; most candidates leave stage 4 after a
  // block or two, having read only the rows of its first windows.
  int bound_rows = 0;
  double path_total = 0.0;  // stage 5's monotone path bound, in cost units
  // Positions: the library clip's largest |component| over its rows
  // [0, bound_rows) of bound_values_f (the query's is PreparedQuery's).
  double bound_magnitude = 0.0;

  // Frees every buffer above `bytes` (each worker, after a query: a query of
  // long clips without a band can need gigabytes of cells, which a server
  // must not hold while idle). A new buffer above goes in its list too.
  void release_buffers_above(std::size_t bytes);
};

// The calling thread's workspace. It outlives the query, so that a process
// answering many queries (the server, a Python Index, --queries-from-index)
// does not fault in fresh buffers for every one: it keeps the largest
// buffers a query of this thread has needed.
Workspace& thread_workspace();

struct Ranked {
  double distance;
  int clip;
};
inline bool ranks_before(const Ranked& a, const Ranked& b) {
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

// Whether the joint-cone stage pays, decided by the data: it reads only
// summaries and, on real captures, leaves most far clips before their
// rotations are read (stage 4 would then read them); where the stages before
// it are tight (generated libraries of distinct movements: the envelope) the
// clips that reach it are near ones that it rarely prunes, and it only adds
// its cost. Once kConeSamples candidates have met it, it stays on when it
// pruned at least kConeWorth of them. The candidates met first are the
// nearest by the ordering key (on a library with near copies, nearly all
// pass), so the sample starts at rank kConeSkip of the order. Only speed
// depends on this.
inline constexpr std::int64_t kConeSamples = 64;
inline constexpr std::size_t kConeSkip = 256;
inline constexpr double kConeWorth = 0.25;
class ConeGate {
 public:
  bool use_cones() const { return use_.load(std::memory_order_relaxed); }
  void record(bool pruned) {
    const std::int64_t seen = seen_.fetch_add(1, std::memory_order_relaxed) + 1;
    if (pruned) pruned_.fetch_add(1, std::memory_order_relaxed);
    if (seen == kConeSamples) {
      use_.store(pruned_.load(std::memory_order_relaxed) >= kConeWorth * kConeSamples,
                 std::memory_order_relaxed);
    }
  }

 private:
  std::atomic<std::int64_t> seen_{0}, pruned_{0};
  std::atomic<bool> use_{true};
};

enum Stage {
  kClipBox,
  kSegmentBox,
  kEnvelope,
  kJointCones,
  kJointMinima,
  kColumnMinima,
  kStageCount
};
inline constexpr const char* kStageNames[kStageCount] = {
    "clip_box", "segment_box", "envelope", "joint_cones", "joint_minima", "column_minima"};

class ClipEngine {
 public:
  ClipEngine(const ClipView& query, const SearchLibrary& library, const SearchOptions& options);

  // The exact top `capacity` (distance order) over the candidates.
  std::vector<Ranked> run(std::size_t capacity, SearchStats& stats);

  // The order in which candidates are met: the lock-step distance between
  // the centres of the query's segment boxes and those of the library
  // clip's segments at the same relative time (1 - |dot| of the normalized
  // centres per joint, or the centres' distance), weighted by segment size.
  // The box bounds are near zero for real captures (a box of quaternion
  // components over half a second of motion holds almost every direction a
  // query frame points to), so their order is close to arbitrary there; the
  // centres follow the motion. Reads only the segment boxes.
  double ordering_key(int c, Workspace& work);

  // Every bound of the cascade for clip c, unabandoned, in distance units.
  std::vector<double> bounds(int c);

  // The first library frame matched to each query frame (full DTW of one clip).
  std::vector<int> alignment(int c);

  // From now on run() keeps the alignment of every clip whose DTW it
  // computes, and alignment(c) returns it instead of running that DTW again
  // (the same cells, so the same path): a rerank aligns its shortlist, every
  // clip of which run() has just aligned. Each kept path is n ints.
  void keep_alignments();

 private:
  // The distance of clip c, or +inf with `out_stage` set to the bound that pruned it.
  // `probe`: one of the first candidates met; its envelope bound is
  // computed whole and compared with its distance (see EnvelopeProbe).
  // `cone_sample`: counted by the ConeGate (see kConeSkip).
  __attribute__((noinline)) double evaluate(int c, TopK& top, Workspace& work, Stage& out_stage,
                                            bool probe = false, bool cone_sample = false);

  double bound_of(const std::vector<double>& columns) const;

  // Stage 2: per query segment (16 frames), its box against the library's
  // segment boxes merged over the segment's whole warping window.
  __attribute__((noinline)) double segment_bound(int c, const BandGeometry& g, Workspace& work);

  // Stage 2's term of segment s is a bound of each of its columns' terms.
  void set_segment_columns(std::size_t s, double value, Workspace& work) const;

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
                                                TopK* top);

  // The clip's stored 16-frame segment boxes, or computed into the workspace.
  std::span<const double> library_segments(int c, Workspace& work);

  // The clip's joint cones (angular): the stored ones, else (`compute`)
  // computed into the workspace from its rotations, else empty.
  std::span<const double> library_cones(int c, Workspace& work, bool compute);

  // Stage "joint_cones" (angular), from the summaries only: per joint, the
  // best |dot| a query frame can reach inside the cones of the library
  // segments its window touches (cone_best_block), a block of kJointBlock
  // columns at a time, abandoning like stage 4. A lower bound of stage 4's
  // terms that needs no clip data: most far clips leave here.
  void close_angle_block(Workspace& work, int joints, int j0, int count, double slack,
                         double& closed) const;
  // `kept`: the library's float copy of `cones` (cones_as_floats), or empty.
  __attribute__((noinline)) bool joint_cones(const ClipView& clip, const BandGeometry& g,
                                             std::span<const double> cones,
                                             std::span<const float> kept, Workspace& work,
                                             TopK* top);

  // The clip's values for the per-joint stages, only sized here: filled on
  // demand, a few rows ahead of the stage that reads them (angular:
  // normalize_rows(); positions: their float copy).
  void bound_values(const ClipView& clip, Workspace& work) const;
  // Angular: library frames [0, rows) of work.bound_values normalized (and
  // of work.bound_values_f when `as_float`).
  void normalize_rows(const ClipView& clip, int rows, bool as_float, Workspace& work) const;

  // Stage 4: per joint, the best match within each query frame's window
  // (max |dot| or min squared distance over W(j), no acos per cell): each
  // joint may take its best at a different library frame, so the sum over
  // joints is a lower bound of the column minimum. Columns close as the rows
  // pass them; abandons like stage 5.
  __attribute__((noinline)) bool joint_minima(const ClipView& clip, const BandGeometry& g,
                                              Workspace& work, TopK* top);

  // Stage 4, angular: the per-joint maxima of |dot| in single precision
  // (joint_best_block), a block of kJointBlock query columns at a time, each
  // raised by kFloatDotSlack before its angle; abandons after each block.
  __attribute__((noinline)) bool joint_minima_angular(const ClipView& clip, const BandGeometry& g,
                                                      Workspace& work, TopK* top);

  // Stage 5, angular: per query frame, the minimum over its window of
  // angular_cell_bound_row's lower bound of the cell's score terms, closing
  // columns and abandoning (with `top`) as fill_cells does.
  __attribute__((noinline)) bool cell_bound_minima(const ClipView& clip, const BandGeometry& g,
                                                   Workspace& work, TopK* top);

  // Stage 5 (with `top`): the band's costs row by row, each query frame's
  // minimum over its window once final, abandoning when the minima so far
  // plus the bounds of the columns still open exceed the threshold. Without
  // `top`, just the costs. Returns false when abandoned.
  __attribute__((noinline)) bool fill_cells(int c, const BandGeometry& g, Workspace& work,
                                            TopK* top, Stage* out_stage);

  DtwResult run_dtw_on_cells(const BandGeometry& g, const Workspace& work) const;

  const ClipView& query_;
  const SearchLibrary& library_;
  const SearchOptions& options_;
  PreparedQuery prepared_;
  BandGeometries geometries_;
  double scale_ = 0.0;
  double cell_slack_ = 0.0;
  EnvelopeProbe probe_;
  ConeGate cone_gate_;
  // keep_alignments: per clip, its path once its DTW was computed (each
  // clip is evaluated by one thread, once, so its slot needs no lock).
  bool keep_alignments_ = false;
  bool prune_ = true;  // options.prune, unless no bound can prune (run)
  // The cone stage reads the library's float copy of the cones (not on a
  // library's first search, nor without AVX-512).
  bool keep_float_cones_ = false;
  std::vector<std::vector<int>> kept_alignments_;
};

}  // namespace motionsim::detail::clip_mode
