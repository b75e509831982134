#pragma once
// Shared pieces of the clip and subsequence engines.

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "motionsim/search/search.h"
#include "motionsim/search/search_library.h"
#include "warp/dtw_band.h"
#include "warp/dtw_cost.h"

namespace motionsim::detail {

// The query, laid out once for every candidate.
struct PreparedQuery {
  PreparedQuery(const ClipView& query, DtwCost cost);
  DtwCost cost;
  int frames = 0;
  int joints = 0;
  int width = 0;
  DtwTargetColumns columns;      // the cost rows' target side
  std::vector<double> prepared;  // frames x joints x width, as the cost reads them
  // Boxes of the query's 16-frame segments, and each segment's frame count.
  std::vector<double> segment_boxes;
  std::vector<int> segment_sizes;
  // Angular: the segment boxes transposed, value r (lo[4] then hi[4]) of
  // joint q at segment_boxes_t[(q * 8 + r) * segment_stride + s], for the
  // clip box bound taken across segments (box_dots_across).
  std::vector<double> segment_boxes_t;
  std::size_t segment_stride = 0;
  // The prepared values component-major (value c of joint q at frame j at
  // component_major[(q * width + c) * stride + j]), for the per-joint stage.
  std::vector<double> component_major;
  std::size_t stride = 0;
  // The same as float, row stride stride_f (a multiple of kJointBlock,
  // zero-padded), for the single-precision stages, and the largest
  // |component| (the float copies' margin for positions).
  std::vector<float> component_major_f;
  std::size_t stride_f = 0;
  double magnitude = 0.0;
  // Angular: clip mode's ordering_key's query side, kCentreWidth values per
  // segment and joint (the segment box's centre lo + hi, unnormalized, then
  // its squared norm), the same sums in the same order once per query.
  static constexpr std::size_t kCentreWidth = 5;
  std::vector<double> order_centres;
  // The query side of the aligned distance (as PairScorer reads it): the
  // normalized rotations (angular) or the positions (position), frame-major.
  std::vector<Eigen::Quaterniond> normalized;
  std::vector<Eigen::Vector3d> positions;
};

// A stored summary when it has the expected size, else nothing (the caller
// computes it from the features).
inline std::span<const double> stored_summary(std::span<const double> values,
                                              std::size_t expected_size) {
  return values.size() == expected_size ? values : std::span<const double>();
}

// Whole-clip box of one library clip (2 * width * joints values), from its
// summaries when they hold it, else computed from the clip's features.
std::vector<double> clip_box(const ClipView& clip, const ClipSummaries& summaries, DtwCost cost);
// The same without a copy when stored (else computed into `scratch`).
std::span<const double> clip_box(const ClipView& clip, const ClipSummaries& summaries, DtwCost cost,
                                 std::vector<double>& scratch);

// First bound of both modes: sum over query segments s and joints q of
// |s| * box_box_bound(query box of s, clip box), in cost units (not divided
// by n J).
double clip_box_bound_total(const PreparedQuery& query, std::span<const double> box);

// The score terms of clip mode over already aligned frames: the lock-step
// distance exactly as PairScorer computes it (angular_distance_total /
// position_distance_total over normalized quaternions / positions).
double aligned_distance(const ClipView& library_clip, const ClipView& query,
                        std::span<const int> input_frame_of_target, DtwCost cost);

// The clip's rotations normalized as PairScorer normalizes them, frame-major.
std::vector<Eigen::Quaterniond> normalized_rotations(const ClipView& clip);
// The clip's positions as vectors, frame-major.
std::vector<Eigen::Vector3d> position_vectors(const ClipView& clip);
// aligned_distance (positions) from the query's positions as vectors
// (PreparedQuery::positions), the library side built in `scratch`: the same
// values.
double aligned_position_distance(const ClipView& library_clip,
                                 std::span<const Eigen::Vector3d> query_positions,
                                 std::span<const int> input_frame_of_target,
                                 std::vector<Eigen::Vector3d>& scratch);
// aligned_distance (angular) from the query's normalized_rotations (one
// query frame per entry of input_frame_of_target), the library side built
// in `scratch` (a search reuses both from clip to clip): the same values.
double aligned_angular_distance(const ClipView& library_clip,
                                std::span<const Eigen::Quaterniond> query_normalized,
                                std::span<const int> input_frame_of_target,
                                std::vector<Eigen::Quaterniond>& scratch);

// The library clip aligned onto the query by DTW computed plainly (band,
// the whole band's cells, the recursion): what clip_distance and
// rerank_score both start from.
DtwResult plain_clip_dtw(const ClipView& library_clip, const ClipView& query, DtwCost by,
                         std::optional<double> band);

// Checks shared by both modes (Error(kInvalidArgument) / Error(kIncompatible)).
void check_search_inputs(const ClipView& query, std::span<const ClipView> library,
                         const SearchOptions& options);

// Runs `body` in an arena of options.threads threads (0: default).
void run_in_arena(int threads, const std::function<void()>& body);

SearchResult search_subsequences(const ClipView& query, const SearchLibrary& library,
                                 const SearchOptions& options);

// The cascade's bounds of one library clip (clip mode), in distance units and
// cascade order: clip_box, segment_box, envelope, joint_cones, joint_minima, column_minima (each
// including the ones before it where the engine does), without abandoning.
// For the tests: each must be at most clip_distance.
std::vector<double> clip_mode_bounds(const ClipView& query, const ClipView& library_clip,
                                     DtwCost by, std::optional<double> band,
                                     const ClipSummaries& summaries = {});

// A double that only decreases, shared by threads.
class SharedThreshold {
 public:
  double get() const { return value_.load(std::memory_order_relaxed); }
  void lower_to(double v) {
    double current = value_.load(std::memory_order_relaxed);
    while (v < current && !value_.compare_exchange_weak(current, v, std::memory_order_relaxed)) {
    }
  }

 private:
  std::atomic<double> value_{std::numeric_limits<double>::infinity()};
};

}  // namespace motionsim::detail
