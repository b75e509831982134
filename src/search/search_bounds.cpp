#include "search/search_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "motionsim/core/error.h"
#include "warp/dtw_cost.h"
#include "warp/fast_acos.h"

namespace motionsim::detail {
namespace {

constexpr double kAngularScale = 2.0 / std::numbers::pi;

// (2/pi) acos(min(1, u + slack)), lowered by the acos error: never above the
// angle of any pair whose |dot| is at most u (docs/search.md).
double angle_bound(double u) {
  const double x = std::min(1.0, u + kDotSlack);
  const double angle = kAngularScale * fast_acos_unit(x) - 4e-15;
  return angle > 0.0 ? angle : 0.0;
}

}  // namespace

std::vector<double> prepared_values(std::span<const double> values, int frames, int joints, DtwCost cost) {
  const int width = cost_width(cost);
  std::vector<double> out(static_cast<std::size_t>(frames) * joints * width);
  for (int f = 0; f < frames; ++f) {
    prepare_cost_input(values.data() + static_cast<std::size_t>(f) * joints * width, joints, cost,
                       out.data() + static_cast<std::size_t>(f) * joints * width);
  }
  return out;
}

std::vector<double> prepared_values(const ClipView& clip, DtwCost cost) {
  return prepared_values(cost == DtwCost::kAngular ? clip.rotations : clip.positions, clip.frame_count,
                         clip.joint_count, cost);
}

void append_box(const double* prepared, int first, int last, int joints, int width, std::vector<double>& out) {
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

void merge_boxes(const double* boxes, int s0, int s1, int joints, int width, double* out) {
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
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double gap = std::max({0.0, box[c] - value[c], value[c] - box[3 + c]});
    sum += gap * gap;
  }
  return std::sqrt(sum);
}

double box_box_bound(const double* a, const double* b, DtwCost cost) {
  if (cost == DtwCost::kAngular) {
    double high = 0.0;
    double low = 0.0;
    for (int c = 0; c < 4; ++c) {
      const double p0 = a[c] * b[c];
      const double p1 = a[c] * b[4 + c];
      const double p2 = a[4 + c] * b[c];
      const double p3 = a[4 + c] * b[4 + c];
      high += std::max({p0, p1, p2, p3});
      low += std::min({p0, p1, p2, p3});
    }
    return angle_bound(std::max(high, -low));
  }
  double sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double gap = std::max({0.0, a[c] - b[3 + c], b[c] - a[3 + c]});
    sum += gap * gap;
  }
  return std::sqrt(sum);
}

}  // namespace motionsim::detail
