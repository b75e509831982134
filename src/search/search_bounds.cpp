// The search's lower bounds on boxes: prepared values, segment boxes and
// their bounds against values and other boxes (search_bounds.h); the
// per-cell and per-joint kernels are in search_cell_bounds.cpp.

#include "search/search_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "motionsim/core/error.h"
#include "warp/dtw_cost.h"

namespace motionsim::detail {
namespace {

// (4/pi) shrunk by kBoxAngleShrink, which covers the few roundings of
// box_angle_bound (each below 2^-53 relative).
constexpr double kBoxAngleScale = (4.0 / std::numbers::pi) * (1.0 - kBoxAngleShrink);

// A lower bound of (2/pi) acos(min(1, u + slack)), so never above the angle
// of any pair whose |dot| is at most u: with z = (1 - x) / 2, (2/pi) acos x =
// (4/pi) asin(sqrt z) >= (4/pi) sqrt(z) (1 + z/6 + 3 z^2/40), asin's Taylor
// series truncated (it has no negative term; docs/search.md, column_minima).
// A square root and three multiply-adds where acos takes a degree-11
// polynomial and two branches' selects; at most 0.8% below the angle (at
// |dot| = 0), far less at the small angles that decide a search.
inline double box_angle_bound(double u) {
  const double sum = u + kDotSlack;
  const double x = sum > 1.0 ? 1.0 : sum;
  const double z = 0.5 - 0.5 * x;
  return kBoxAngleScale * std::sqrt(z) * (1.0 + z * (1.0 / 6.0 + z * (3.0 / 40.0)));
}

double angle_bound(double u) { return box_angle_bound(u); }

}  // namespace

void prepared_values(std::span<const double> values, int frames, int joints, DtwCost cost,
                     std::vector<double>& out) {
  const int width = cost_width(cost);
  out.resize(static_cast<std::size_t>(frames) * joints * width);
  for (int f = 0; f < frames; ++f) {
    prepare_cost_input(values.data() + static_cast<std::size_t>(f) * joints * width, joints, cost,
                       out.data() + static_cast<std::size_t>(f) * joints * width);
  }
}

std::vector<double> prepared_values(std::span<const double> values, int frames, int joints,
                                    DtwCost cost) {
  std::vector<double> out;
  prepared_values(values, frames, joints, cost, out);
  return out;
}

void prepared_values(const ClipView& clip, DtwCost cost, std::vector<double>& out) {
  prepared_values(cost == DtwCost::kAngular ? clip.rotations : clip.positions, clip.frame_count,
                  clip.joint_count, cost, out);
}

std::vector<double> prepared_values(const ClipView& clip, DtwCost cost) {
  return prepared_values(cost == DtwCost::kAngular ? clip.rotations : clip.positions,
                         clip.frame_count, clip.joint_count, cost);
}

void append_box(const double* prepared, int first, int last, int joints, int width,
                std::vector<double>& out) {
  const std::size_t base = out.size();
  out.resize(base + static_cast<std::size_t>(joints) * 2 * width);
  double* box = out.data() + base;
  for (int q = 0; q < joints; ++q) {
    double* lo = box + static_cast<std::size_t>(q) * 2 * width;
    double* hi = lo + width;
    for (int c = 0; c < width; ++c) {
      lo[c] = std::numeric_limits<double>::infinity();
      hi[c] = -std::numeric_limits<double>::infinity();
    }
    for (int f = first; f <= last; ++f) {
      const double* v = prepared + (static_cast<std::size_t>(f) * joints + q) * width;
      for (int c = 0; c < width; ++c) {
        lo[c] = std::min(lo[c], v[c]);
        hi[c] = std::max(hi[c], v[c]);
      }
    }
  }
}

namespace {

// merge_boxes with the width known at compile time, so that each joint's lo
// and hi halves are one vector min and one vector max.
template <int W>
void merge_boxes_fixed(const double* boxes, int s0, int s1, int joints, double* out) {
  const std::size_t per = static_cast<std::size_t>(joints) * 2 * W;
  if (s1 <= s0) {
    std::copy(boxes + per * s0, boxes + per * (s0 + 1), out);
    return;
  }
  // The first two boxes merged straight into out (no copy of the first),
  // the same operands in the same order as merging into a copy of it.
  const double* first = boxes + per * s0;
  const double* second = first + per;
  for (std::size_t k = 0; k < per; k += 2 * W) {
    for (int c = 0; c < W; ++c) {
      out[k + c] = first[k + c] < second[k + c] ? first[k + c] : second[k + c];
      out[k + W + c] = first[k + W + c] > second[k + W + c] ? first[k + W + c] : second[k + W + c];
    }
  }
  for (int s = s0 + 2; s <= s1; ++s) {
    const double* b = boxes + per * s;
    for (int q = 0; q < joints; ++q) {
      double* o = out + static_cast<std::size_t>(q) * 2 * W;
      const double* x = b + static_cast<std::size_t>(q) * 2 * W;
      for (int c = 0; c < W; ++c) {
        o[c] = o[c] < x[c] ? o[c] : x[c];
        o[W + c] = o[W + c] > x[W + c] ? o[W + c] : x[W + c];
      }
    }
  }
}

}  // namespace

void merge_boxes(const double* boxes, int s0, int s1, int joints, int width, double* out) {
  if (width == 4) return merge_boxes_fixed<4>(boxes, s0, s1, joints, out);
  if (width == 3) return merge_boxes_fixed<3>(boxes, s0, s1, joints, out);
  const std::size_t per = static_cast<std::size_t>(joints) * 2 * width;
  std::copy(boxes + per * s0, boxes + per * (s0 + 1), out);
  for (int s = s0 + 1; s <= s1; ++s) {
    const double* b = boxes + per * s;
    for (int q = 0; q < joints; ++q) {
      const std::size_t o = static_cast<std::size_t>(q) * 2 * width;
      for (int c = 0; c < width; ++c) {
        out[o + c] = std::min(out[o + c], b[o + c]);
        out[o + width + c] = std::max(out[o + width + c], b[o + width + c]);
      }
    }
  }
}

double dot_box_bound(const double* value, const double* box) {
  double high = 0.0;
  double low = 0.0;
  for (int c = 0; c < 4; ++c) {
    const double a = value[c] * box[c];
    const double b = value[c] * box[4 + c];
    high += std::max(a, b);
    low += std::min(a, b);
  }
  return std::max(high, -low);
}

double value_box_bound(const double* value, const double* box, DtwCost cost) {
  if (cost == DtwCost::kAngular) {
    // For p in the box, p . q lies in [low, high]; |p . q| <= max(high, -low).
    double high = 0.0;
    double low = 0.0;
    for (int c = 0; c < 4; ++c) {
      const double a = value[c] * box[c];
      const double b = value[c] * box[4 + c];
      high += std::max(a, b);
      low += std::min(a, b);
    }
    return angle_bound(std::max(high, -low));
  }
  return std::sqrt(value_gap_sq(value, box));
}

double box_box_bound(const double* a, const double* b, DtwCost cost) {
  if (cost == DtwCost::kAngular) return angle_bound(box_box_dot(a, b));
  return std::sqrt(box_gap_sq(a, b));
}

double box_pairs_bound(const double* a, std::size_t a_step, const double* b, std::size_t b_step,
                       int count, DtwCost cost, double* scratch) {
  if (cost != DtwCost::kAngular) {
    for (int k = 0; k < count; ++k) scratch[k] = box_gap_sq(a + a_step * k, b + b_step * k);
    square_roots(scratch, count, scratch);
    double sum = 0.0;
    for (int k = 0; k < count; ++k) sum += scratch[k];
    return sum;
  }
  for (int k = 0; k < count; ++k) scratch[k] = box_box_dot(a + a_step * k, b + b_step * k);
  angle_bounds(scratch, count, scratch);
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += scratch[k];
  return sum;
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void box_dots_across(
    const double* a, std::size_t stride, int count, const double* b, double* out) {
  for (int s = 0; s < count; ++s) {
    double high = 0.0;
    double low = 0.0;
    for (int c = 0; c < 4; ++c) {
      add_interval_product(a[c * stride + s], a[(4 + c) * stride + s], b[c], b[4 + c], high, low);
    }
    out[s] = high > -low ? high : -low;
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void square_roots(const double* in,
                                                                               int count,
                                                                               double* out) {
  for (int i = 0; i < count; ++i) out[i] = std::sqrt(in[i]);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void centre_distances(
    const double* dot, const double* norm_sq, int count, double* out) {
  for (int k = 0; k < count; ++k) {
    const double norm = std::sqrt(norm_sq[k]);
    // The quotient taken unconditionally (a select, not a branch, so that
    // the loop vectorizes); where norm is 0 it is discarded.
    const double term = 1.0 - std::fabs(dot[k]) / norm;
    out[k] = norm > 0.0 ? term : 1.0;
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void angle_bounds(const double* u,
                                                                               int count,
                                                                               double* out) {
  for (int i = 0; i < count; ++i) out[i] = box_angle_bound(u[i]);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void normalize_for_bounds(
    const double* wxyz, std::size_t count, double* out) {
  for (std::size_t k = 0; k < count; ++k) {
    const double w = wxyz[4 * k], x = wxyz[4 * k + 1], y = wxyz[4 * k + 2], z = wxyz[4 * k + 3];
    const double inv = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
    out[4 * k] = x * inv;
    out[4 * k + 1] = y * inv;
    out[4 * k + 2] = z * inv;
    out[4 * k + 3] = w * inv;
  }
}

double joints_box_bound(const double* values, const double* boxes, int joints, DtwCost cost) {
  // The joints' bounds a batch at a time: the |dot| bounds (angular) or
  // squared gaps (positions), then their angles or roots in one pass.
  constexpr int kMaxBatch = 64;
  double u[kMaxBatch];
  double sum = 0.0;
  const bool angular = cost == DtwCost::kAngular;
  const int width = angular ? 4 : 3;
  for (int first = 0; first < joints; first += kMaxBatch) {
    const int count = std::min(kMaxBatch, joints - first);
    for (int k = 0; k < count; ++k) {
      const double* value = values + static_cast<std::size_t>(width) * (first + k);
      const double* box = boxes + static_cast<std::size_t>(2 * width) * (first + k);
      u[k] = angular ? dot_box_bound(value, box) : value_gap_sq(value, box);
    }
    if (angular) {
      angle_bounds(u, count, u);
    } else {
      square_roots(u, count, u);
    }
    for (int k = 0; k < count; ++k) sum += u[k];
  }
  return sum;
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void joint_best_row(
    const double* input, const double* columns, std::size_t stride, int joints, DtwCost cost,
    int lo, int hi, double* best) {
  if (cost == DtwCost::kAngular) {
    for (int q = 0; q < joints; ++q) {
      const double a0 = input[4 * q], a1 = input[4 * q + 1], a2 = input[4 * q + 2],
                   a3 = input[4 * q + 3];
      const double* b0 = columns + (static_cast<std::size_t>(q) * 4 + 0) * stride;
      const double* b1 = columns + (static_cast<std::size_t>(q) * 4 + 1) * stride;
      const double* b2 = columns + (static_cast<std::size_t>(q) * 4 + 2) * stride;
      const double* b3 = columns + (static_cast<std::size_t>(q) * 4 + 3) * stride;
      double* out = best + static_cast<std::size_t>(q) * stride;
      for (int j = lo; j <= hi; ++j) {
        const double dot = std::fabs(a0 * b0[j] + a1 * b1[j] + a2 * b2[j] + a3 * b3[j]);
        out[j] = out[j] > dot ? out[j] : dot;
      }
    }
    return;
  }
  for (int q = 0; q < joints; ++q) {
    const double a0 = input[3 * q], a1 = input[3 * q + 1], a2 = input[3 * q + 2];
    const double* b0 = columns + (static_cast<std::size_t>(q) * 3 + 0) * stride;
    const double* b1 = columns + (static_cast<std::size_t>(q) * 3 + 1) * stride;
    const double* b2 = columns + (static_cast<std::size_t>(q) * 3 + 2) * stride;
    double* out = best + static_cast<std::size_t>(q) * stride;
    for (int j = lo; j <= hi; ++j) {
      const double dx = a0 - b0[j], dy = a1 - b1[j], dz = a2 - b2[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      out[j] = out[j] < d2 ? out[j] : d2;
    }
  }
}

}  // namespace motionsim::detail
