#include "io/fbx_curve.h"

#include <algorithm>
#include <cmath>

#include "io/fbx_validate.h"

namespace motionsim::detail {
namespace {

double seconds(std::int64_t ticks) {
  return static_cast<double>(ticks) / static_cast<double>(kFbxTicksPerSecond);
}

// Catmull-Rom slope (value per second) at key k.
double catmull_rom_slope(const FbxCurve& curve, std::size_t k) {
  const std::size_t last = curve.times.size() - 1;
  const std::size_t a = k == 0 ? 0 : k - 1;
  const std::size_t b = std::min(k + 1, last);
  const double dt = seconds(curve.times[b] - curve.times[a]);
  return dt > 0.0 ? (curve.values[b] - curve.values[a]) / dt : 0.0;
}

double bezier(double p0, double p1, double p2, double p3, double u) {
  const double v = 1.0 - u;
  return v * v * v * p0 + 3.0 * v * v * u * p1 + 3.0 * v * u * u * p2 + u * u * u * p3;
}

double cubic(const FbxCurve& curve, std::size_t k, std::int64_t time) {
  const FbxKeySegment& segment = curve.segments[k];
  const double v0 = curve.values[k];
  const double v1 = curve.values[k + 1];
  const double d = seconds(curve.times[k + 1] - curve.times[k]);
  double s0 = segment.right_slope;
  double s1 = segment.next_left_slope;
  if (segment.tcb) {
    s0 = catmull_rom_slope(curve, k);
    s1 = catmull_rom_slope(curve, k + 1);
  }
  const double w0 = std::clamp(segment.right_weight, 0.0, 1.0);
  const double w1 = std::clamp(segment.next_left_weight, 0.0, 1.0);
  // Bezier control points in (fraction of the segment, value).
  const double x1 = w0;
  const double x2 = 1.0 - w1;
  const double y1 = v0 + s0 * w0 * d;
  const double y2 = v1 - s1 * w1 * d;
  const double x = static_cast<double>(time - curve.times[k]) /
                   static_cast<double>(curve.times[k + 1] - curve.times[k]);
  double u = x;
  if (std::abs(w0 - 1.0 / 3.0) > 1e-12 || std::abs(w1 - 1.0 / 3.0) > 1e-12) {
    // Solve bezier(0, x1, x2, 1, u) = x. With weights in [0, 1] the time
    // polynomial is monotone or nearly so; bisection finds a root regardless.
    double lo = 0.0;
    double hi = 1.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (bezier(0.0, x1, x2, 1.0, mid) < x ? lo : hi) = mid;
    }
    u = 0.5 * (lo + hi);
  }
  return bezier(v0, y1, y2, v1, u);
}

}  // namespace

double evaluate_fbx_curve(const FbxCurve& curve, std::int64_t time, std::size_t& cursor) {
  const std::vector<std::int64_t>& times = curve.times;
  const std::size_t n = times.size();
  if (time <= times.front()) {
    // At the first key's time, the last of any keys sharing it.
    std::size_t k = 0;
    while (k + 1 < n && times[k + 1] == times.front() && time == times.front()) ++k;
    return curve.values[k];
  }
  if (time >= times.back()) return curve.values.back();
  // k: the last key with times[k] <= time.
  std::size_t k = cursor < n ? cursor : 0;
  if (times[k] > time) k = 0;
  if (k + 1 < n && times[k + 1] <= time && (k + 2 >= n || times[k + 2] > time)) {
    ++k;  // the next segment: the common case for increasing times
  } else if (k + 1 < n && times[k + 1] <= time) {
    const auto it =
        std::upper_bound(times.begin() + static_cast<std::ptrdiff_t>(k), times.end(), time);
    k = static_cast<std::size_t>(it - times.begin()) - 1;
  }
  cursor = k;
  if (times[k] == time) return curve.values[k];
  if (curve.segments.empty()) {  // attributes not loaded (or absent): linear
    const double u =
        static_cast<double>(time - times[k]) / static_cast<double>(times[k + 1] - times[k]);
    return curve.values[k] + (curve.values[k + 1] - curve.values[k]) * u;
  }
  const FbxKeySegment& segment = curve.segments[k];
  switch (segment.interpolation) {
    case FbxKeySegment::Interpolation::kConstant:
      return segment.constant_next ? curve.values[k + 1] : curve.values[k];
    case FbxKeySegment::Interpolation::kLinear: {
      const double u =
          static_cast<double>(time - times[k]) / static_cast<double>(times[k + 1] - times[k]);
      return curve.values[k] + (curve.values[k + 1] - curve.values[k]) * u;
    }
    case FbxKeySegment::Interpolation::kCubic:
      return cubic(curve, k, time);
  }
  return curve.values[k];
}

}  // namespace motionsim::detail
