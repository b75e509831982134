#pragma once
// Small smooth curve building blocks for the synthetic movements.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <vector>

namespace motionsim::detail {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// 0 below `begin`, 1 above `end`, C1-smooth in between.
inline double smoothstep(double begin, double end, double x) {
  const double t = std::clamp((x - begin) / (end - begin), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// A smooth bump: 1 at 0, falling to 0 at +/- pi (raised cosine to `power`),
// periodic in x. Used for gait peaks such as the knee flexion of the swing.
inline double bump(double x, double power) { return std::pow(0.5 * (1.0 + std::cos(x)), power); }

// 1 inside [begin, end] with smooth ramps of width `ramp` either side.
inline double window(double begin, double end, double ramp, double x) {
  return smoothstep(begin - ramp, begin, x) * (1.0 - smoothstep(end, end + ramp, x));
}

struct Key {
  double u;
  double value;
};

// Keyframed curve: cubic Hermite through the keys with Catmull-Rom tangents
// (zero at the first and last key), so the motion keeps its velocity
// through inner keys instead of stopping at each. Keys sorted by u; constant
// outside the first and last key.
inline double keyframes(std::initializer_list<Key> key_list, double u) {
  const Key* keys = key_list.begin();
  const int n = static_cast<int>(key_list.size());
  if (u <= keys[0].u) return keys[0].value;
  if (u >= keys[n - 1].u) return keys[n - 1].value;
  int i = 0;
  while (keys[i + 1].u < u) ++i;
  const auto tangent = [&](int k) {
    if (k == 0 || k == n - 1) return 0.0;
    return (keys[k + 1].value - keys[k - 1].value) / (keys[k + 1].u - keys[k - 1].u);
  };
  const double h = keys[i + 1].u - keys[i].u;
  const double t = (u - keys[i].u) / h;
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * keys[i].value + (t3 - 2 * t2 + t) * h * tangent(i) +
         (-2 * t3 + 3 * t2) * keys[i + 1].value + (t3 - t2) * h * tangent(i + 1);
}

}  // namespace motionsim::detail
