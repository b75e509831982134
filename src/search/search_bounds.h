#pragma once
// Lower bounds of the search cascade (docs/search.md has the proofs), the
// per-clip boxes they read, and their names.
//
// Boxes: per joint, the component-wise minimum then maximum of the values the
// cost reads (prepare_cost_input): 2 * width doubles per joint, width 4
// (normalized quaternion, Eigen order) or 3 (root-relative position).

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "motionsim/search/clip_features.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim::detail {

inline constexpr int kSegmentFrames = 16;

inline constexpr const char* kRotBoxName = "search.v1.rot_box";
inline constexpr const char* kPosBoxName = "search.v1.pos_box";
inline constexpr const char* kRotSegName = "search.v1.rot_seg";
inline constexpr const char* kPosSegName = "search.v1.pos_seg";

// Joint cones (docs/search.md, "joint_cones"): per library segment of
// cone_frames(fps) frames (about kConeSeconds of motion whatever the frame
// rate) and joint, the centre c (a unit quaternion, Eigen order) and cos and
// sin of a radius rho with theta(c, p) <= rho for every frame's p of the
// segment, theta(p, r) = acos|p.r|: kConeWidth values, segment-major.
inline constexpr const char* kRotConeName = "search.v2.rot_cone";
inline constexpr double kConeSeconds = 0.1;
inline constexpr int kConeWidth = 6;
int cone_frames(double fps);
inline int cone_count(int frames, int length) { return (frames + length - 1) / length; }
// The cones of `frames` prepared frames (angular), `length` frames each
// (the last may be shorter), appended to `out`.
void append_cones(const double* prepared, int frames, int joints, int length,
                  std::vector<double>& out);

inline int cost_width(DtwCost cost) { return cost == DtwCost::kAngular ? 4 : 3; }
inline int segment_count(int frames) { return (frames + kSegmentFrames - 1) / kSegmentFrames; }

// The clip's values as the cost reads them: frames x joints x width.
std::vector<double> prepared_values(const ClipView& clip, DtwCost cost);
std::vector<double> prepared_values(std::span<const double> values, int frames, int joints,
                                    DtwCost cost);
// The same into `out` (resized; its memory reused from clip to clip).
void prepared_values(const ClipView& clip, DtwCost cost, std::vector<double>& out);
void prepared_values(std::span<const double> values, int frames, int joints, DtwCost cost,
                     std::vector<double>& out);

// Boxes of frames [first, last] of prepared values, appended to `out`.
void append_box(const double* prepared, int first, int last, int joints, int width,
                std::vector<double>& out);
// Box of consecutive segment boxes s0..s1 (stored segment-major, 2 * width * joints each) into out.
void merge_boxes(const double* boxes, int s0, int s1, int joints, int width, double* out);

// Slack of the angular bounds: the |dot| the true angle may hide behind
// rounding (see docs/search.md, "Floating point").
inline constexpr double kDotSlack = 1e-14;
// What a computed fast_acos cell cost may exceed a true angle term by, per
// joint, in eq. 1 units: (2 / pi) sqrt(2 kDotSlack) and the acos error.
inline constexpr double kAngularCellSlack = 1e-7;
// What the box stages' angle bound (angle_bounds) is shrunk by: its
// roundings, relative (docs/search.md, "Floating point").
inline constexpr double kBoxAngleShrink = 1e-12;
// Final relative shrink of every bound (summation order of both sides).
inline constexpr double kRelativeSlack = 1e-12;

// Lower bound of one joint's term for a query value (prepared) against a box
// (2 * width values: lo then hi), in the cost's units (eq. 1 for angular).
double value_box_bound(const double* value, const double* box, DtwCost cost);
// Lower bound of one joint's term for any value of box `a` against any of box `b`.
double box_box_bound(const double* a, const double* b, DtwCost cost);

// max(below, above, 0) (0 also for a NaN), without a branch: written as
// comparisons, the compiler makes the zero a branch, which the position
// bounds mispredict about every other time.
inline double gap_of(double below, double above) {
#if defined(__SSE2__)
  const __m128d larger = _mm_max_sd(_mm_set_sd(below), _mm_set_sd(above));
  return _mm_cvtsd_f64(_mm_max_sd(larger, _mm_setzero_pd()));
#else
  return std::max({0.0, below, above});
#endif
}

// Positions: the squared least distance between box a and box b (lo[3] then
// hi[3] each), sum over c of max(0, a_lo - b_hi, b_lo - a_hi)^2 in c order:
// box_box_bound is its square root.
inline double box_gap_sq(const double* a, const double* b) {
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double gap = gap_of(a[c] - b[3 + c], b[c] - a[3 + c]);
    sum += gap * gap;
  }
  return sum;
}
// Positions: the squared distance from a value to a box (lo[3], hi[3]):
// value_box_bound is its square root.
inline double value_gap_sq(const double* value, const double* box) {
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double gap = gap_of(box[c] - value[c], value[c] - box[3 + c]);
    sum += gap * gap;
  }
  return sum;
}
// out[i] = std::sqrt(in[i]) for i < count, vectorized (correctly rounded,
// so the same values); out may be in. The position bounds take their
// squared sums first and their roots in one pass: a root per joint, each
// waited on, cost more than the sums.
void square_roots(const double* in, int count, double* out);

// The |dot| bound u of box_box_bound (angular), before the angle: for every
// p in box a and r in box b (lo[4] then hi[4] each), |p.r| <= u.
// Adds to [low, high] the range of x y over x in [a_lo, a_hi], y in [b_lo,
// b_hi] (the least and largest of the four corner products). Selects, not
// std::min/max, so that loops over it vectorize.
inline void add_interval_product(double a_lo, double a_hi, double b_lo, double b_hi, double& high,
                                 double& low) {
  const double p0 = a_lo * b_lo;
  const double p1 = a_lo * b_hi;
  const double p2 = a_hi * b_lo;
  const double p3 = a_hi * b_hi;
  const double x = p0 > p1 ? p0 : p1;
  const double y = p2 > p3 ? p2 : p3;
  const double v = p0 < p1 ? p0 : p1;
  const double w = p2 < p3 ? p2 : p3;
  high += x > y ? x : y;
  low += v < w ? v : w;
}

inline double box_box_dot(const double* a, const double* b) {
  double high = 0.0;
  double low = 0.0;
  for (int c = 0; c < 4; ++c) add_interval_product(a[c], a[4 + c], b[c], b[4 + c], high, low);
  return high > -low ? high : -low;
}

// out[s] = box_box_dot(box s of a, b) for s < count, box s of `a` stored
// transposed (value r of its lo[4], hi[4] at a[r * stride + s]): the same
// products, maxima and sums in the same order, vectorized across boxes.
void box_dots_across(const double* a, std::size_t stride, int count, const double* b, double* out);

// out[k] = norm_sq[k] > 0 ? 1 - |dot[k]| / sqrt(norm_sq[k]) : 1 (ordering_key's
// centre distance), vectorized; correctly rounded as the scalar expression.
// out may be dot.
void centre_distances(const double* dot, const double* norm_sq, int count, double* out);

// Sum over k < count of box_box_bound(a + k a_step, b + k b_step, cost),
// the angles in one vectorized pass (angle_bounds); `scratch` holds count
// doubles.
double box_pairs_bound(const double* a, std::size_t a_step, const double* b, std::size_t b_step,
                       int count, DtwCost cost, double* scratch);

// The |dot| bound u of value_box_bound (angular), before the angle.
double dot_box_bound(const double* value, const double* box);

// `count` quaternions (w, x, y, z) normalized into Eigen's (x, y, z, w)
// order by a vectorized loop: within an ulp or two of prepare_cost_input,
// enough for the bounds (kDotSlack), not for the cost rows.
void normalize_for_bounds(const double* wxyz, std::size_t count, double* out);

// Sum over `joints` of value_box_bound(values + q * width, boxes + q * 2 * width).
double joints_box_bound(const double* values, const double* boxes, int joints, DtwCost cost);

// out[i] = the angular bound of |dot| <= u[i] (as value_box_bound: a lower
// bound of (2/pi) acos(min(1, u[i] + kDotSlack)) by asin's truncated series),
// vectorized.
void angle_bounds(const double* u, int count, double* out);

// The per-joint stage: for one prepared library frame and query columns
// lo..hi of the query laid out component-major (value c of joint q at frame
// j at columns[(q * width + c) * stride + j]), best[q * stride + j] becomes
// max(best, |dot|) (angular) or min(best, squared distance) (position).
void joint_best_row(const double* input, const double* columns, std::size_t stride, int joints,
                    DtwCost cost, int lo, int hi, double* best);

// The column-minima stage (angular): a lower bound of one joint's score term
// from the computed |dot| of its two quaternions (normalize_for_bounds
// values), without acos or a correctly rounded square root:
// (2/pi) acos(x) = (4/pi) asin(sqrt(z)), z = (1 - x) / 2, and asin(s) >=
// s + s^3/6 + 3 s^5/40 (its Taylor series has no negative term), at
// x = min(1, |dot| + kDotSlack), shrunk by kCellBoundShrink (docs/search.md).
inline constexpr double kCellBoundShrink = 1e-4;
double angle_lower_bound(double abs_dot);

// For one library frame (normalize_for_bounds values, 4 per joint) and the
// query columns lo..hi laid out component-major (as joint_best_row reads
// them): column_min[j] = min(column_min[j], sum_q angle_lower_bound(|p_q .
// r_q(j)|)), up to the rounding kCellBoundShrink covers (the AVX-512 build
// takes the square root as z times the 14-bit reciprocal square root
// estimate, relative error below 2^-14).
void angular_cell_bound_row(const double* input, const double* columns, std::size_t stride,
                            int joints, int lo, int hi, double* column_min);
// The portable build of angular_cell_bound_row (exact square roots; what
// runs without AVX-512), for the tests.
void angular_cell_bound_row_portable(const double* input, const double* columns, std::size_t stride,
                                     int joints, int lo, int hi, double* column_min);

// Stage 5's pass over one row i of the band, cells lo..hi (cell of column
// j = cells[j - lo]): column_min[j] = min(column_min[j], cell) and the
// monotone path bound path[j] = min(path[j], max(cell, column_bound[j]) +
// path[j - 1]) (path[-1] = 0 at row 0, +inf after; docs/search.md, Lemma 3).
// The AVX-512 build takes the recurrence eight columns at a time as a
// (min, +) scan: the same sums of the same non-negative terms, associated
// differently (inside the 1 - kRelativeSlack that covers summation order).
void take_band_row(int i, int lo, int hi, const double* cells, const double* column_bound,
                   double* column_min, double* path);
// The portable build of take_band_row (the serial chain), for the tests.
void take_band_row_portable(int i, int lo, int hi, const double* cells, const double* column_bound,
                            double* column_min, double* path);

// The per-joint stage (angular) in single precision, over a block of up to
// kJointBlock consecutive query columns j0 .. j0 + count - 1: for each joint
// q and column j of the block, best[q * kJointBlock + (j - j0)] = the
// largest computed |p_q(i) . r_q(j)| over the rows i in [r0, r1] whose band
// [band_lo[i], band_hi[i]] contains j. `input`: the clip's
// normalize_for_bounds values as float (frame-major, 4 per joint);
// `columns`: the query's as float, component-major with row stride
// `stride`. The computed value is within kFloatDotSlack of the exact dot of
// the double values (docs/search.md).
inline constexpr int kJointBlock = 16;
inline constexpr double kFloatDotSlack = 1e-6;
void joint_best_block(const float* input, int joints, const float* columns, std::size_t stride,
                      int j0, int count, int r0, int r1, const int* band_lo, const int* band_hi,
                      double* best);
// The portable build of joint_best_block (what runs without AVX-512), for the tests.
void joint_best_block_portable(const float* input, int joints, const float* columns,
                               std::size_t stride, int j0, int count, int r0, int r1,
                               const int* band_lo, const int* band_hi, double* best);

// The per-joint stage (positions) in single precision, over a block of up
// to kJointBlock consecutive query columns j0 .. j0 + count - 1: for each
// joint q and column j of the block, best[q * kJointBlock + (j - j0)] = the
// least computed squared distance |p_q(i) - r_q(j)|^2 over the rows i in
// [r0, r1] whose band [band_lo[i], band_hi[i]] contains j (+inf when none,
// and in the lanes past count). `input`: the clip's positions as float
// (frame-major, 3 per joint); `columns`: the query's as float,
// component-major with row stride `stride` (a multiple of kJointBlock). The
// AVX-512 build computes in float, the portable one in double;
// position_joint_lower_bound turns either into a bound of the exact
// distance of the double values.
void position_best_block(const float* input, int joints, const float* columns, std::size_t stride,
                         int j0, int count, int r0, int r1, const int* band_lo, const int* band_hi,
                         double* best);
// The portable build of position_best_block (what runs without AVX-512), for the tests.
void position_best_block_portable(const float* input, int joints, const float* columns,
                                  std::size_t stride, int j0, int count, int r0, int r1,
                                  const int* band_lo, const int* band_hi, double* best);
// The margin of the float copies (docs/search.md, "Floating point"): with
// `magnitude` at least the largest |component| of the library values plus
// that of the query values, every exact distance |x - y| of the double
// values is at least sqrt(s * kFloatSquareShrink) - (kFloatRoundDistance *
// magnitude + kFloatRoundFloor), s the computed squared distance of their
// float roundings (float arithmetic: relative error below 5 * 2^-24 of s;
// rounding to float: each point moves by at most 2^-24 sqrt(3) times its
// largest |component|, plus the subnormal floor). Clamped at 0.
inline constexpr double kFloatSquareShrink = 1.0 - 16.0 / 16777216.0;
inline constexpr double kFloatRoundDistance = 1.1e-7;
inline constexpr double kFloatRoundFloor = 1e-20;
// Above this magnitude (metres or centimetres: never, for a body) the float
// squares could overflow; stage 4 then runs in double (joint_best_row).
inline constexpr double kFloatPositionLimit = 1e15;
double position_joint_lower_bound(double best_sq, double magnitude);
// sums[l] = the sum over joints q of position_joint_lower_bound(best[q *
// kJointBlock + l], magnitude), for every l < kJointBlock (a block's column
// terms; the same values in every build, summed in joint order).
void position_block_bounds(const double* best, int joints, double magnitude, double* sums);

// The column-minima stage (positions): for one library frame (float, 3 per
// joint) and the query columns lo..hi (float, component-major as
// position_best_block reads them), out[j - lo] = a lower bound of the exact
// cell cost sum_q |x_q - y_q| of the double values: the float squared
// distance's square root through the 14-bit reciprocal square root estimate
// (AVX-512; the portable build: double, exact roots), summed over joints in
// float, times position_cell_shrink(joints), less joints times the margin of
// position_joint_lower_bound (docs/search.md, "Floating point"), clamped at 0.
double position_cell_shrink(int joints);
void position_cell_bound_row(const float* input, const float* columns, std::size_t stride,
                             int joints, int lo, int hi, double magnitude, double* out);
// out[k] = values[k] rounded to float, for k < count; returns the largest
// |values[k]| (0 when count is 0), the magnitude the margins read.
double positions_to_float(const double* values, std::size_t count, float* out);
// The portable build of position_cell_bound_row, for the tests.
void position_cell_bound_row_portable(const float* input, const float* columns, std::size_t stride,
                                      int joints, int lo, int hi, double magnitude, double* out);

// The joint-cone stage over a block of up to kJointBlock query columns j0 ..
// j0 + count - 1: best[q * kJointBlock + (j - j0)] = an upper bound of
// |p.r_q(j)| for every library frame p of joint q in W(j) = [row_lo[j],
// row_hi[j]], from the cones (`length` frames each) that W(j) touches: the
// max over them of cos(max(0, theta(c, r) - rho)) (docs/search.md). The
// query's prepared values component-major, in double (`columns`, row stride
// `stride`: the portable build) and float (`columns_f`, `stride_f`, a
// multiple of kJointBlock: the AVX-512 build). Each |dot| is raised by
// kConeDotSlack (the float rounding of the query, the stored centre and
// the dot) and each result by kConeRoundSlack (the float rounding of the
// cosine formula); the stored centre and radius are floats.
inline constexpr double kConeDotSlack = 1e-6;
inline constexpr double kConeRoundSlack = 1e-6;
// `cones_f`: the same cones as floats (exact: append_cones stores floats),
// read instead of `cones` when cone_blocks_in_float().
bool cone_blocks_in_float();
void cone_best_block(const double* cones, const float* cones_f, int joints, const double* columns,
                     std::size_t stride, const float* columns_f, std::size_t stride_f, int j0,
                     int count, const int* row_lo, const int* row_hi, int length, double* best);
// The portable build of cone_best_block (what runs without AVX-512), for the tests.
void cone_best_block_portable(const double* cones, int joints, const double* columns,
                              std::size_t stride, int j0, int count, const int* row_lo,
                              const int* row_hi, int length, double* best);

}  // namespace motionsim::detail
