#pragma once
// Helpers shared by the synth tests: a plain lock-step angular distance (so
// these tests do not depend on the metrics module) and ground-truth warps.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/skeleton/joint_map.h"

namespace motionsim::testing {

// Rotation of `joint` at fractional frame `t` (slerp between neighbours).
inline Eigen::Quaterniond rotation_at(const Motion& motion, int joint, double t) {
  const int last = motion.frame_count() - 1;
  const int f = std::clamp(static_cast<int>(std::floor(t)), 0, last);
  const int g = std::min(f + 1, last);
  return motion.rotation(f, joint).slerp(t - f, motion.rotation(g, joint));
}

// Mean over `samples` uniformly spaced normalised times and the eight paper
// joints of the angle (degrees) between the two clips' local rotations: the
// paper's angular distance (eq. 1) after uniform time warping to a common length.
inline double mean_angular_distance_deg(const Motion& a, const Motion& b, int samples = 200) {
  const std::vector<int> ja = resolve_joint_map(a.skeleton()).measured();
  const std::vector<int> jb = resolve_joint_map(b.skeleton()).measured();
  double total = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double s = static_cast<double>(i) / (samples - 1);
    for (std::size_t k = 0; k < ja.size(); ++k) {
      const Eigen::Quaterniond qa = rotation_at(a, ja[k], s * (a.frame_count() - 1));
      const Eigen::Quaterniond qb = rotation_at(b, jb[k], s * (b.frame_count() - 1));
      total += qa.angularDistance(qb) * 180.0 / 3.14159265358979323846;
    }
  }
  return total / (samples * static_cast<double>(ja.size()));
}

// The frame of a take with canonical times `canonical` (increasing) at
// canonical time u, by linear interpolation: c^-1(u).
inline double frame_at_canonical_time(const std::vector<double>& canonical, double u) {
  const auto upper = std::lower_bound(canonical.begin(), canonical.end(), u);
  if (upper == canonical.begin()) return 0.0;
  if (upper == canonical.end()) return static_cast<double>(canonical.size() - 1);
  const int hi = static_cast<int>(upper - canonical.begin());
  const double t = (u - canonical[hi - 1]) / (canonical[hi] - canonical[hi - 1]);
  return hi - 1 + t;
}

// Ground-truth warp of take A onto take B: for each frame j of B, the
// (fractional) frame of A showing the same canonical instant, c_A^-1(c_B(j)).
inline std::vector<double> relative_warp(const std::vector<double>& canonical_a,
                                         const std::vector<double>& canonical_b) {
  std::vector<double> out;
  out.reserve(canonical_b.size());
  for (const double u : canonical_b) out.push_back(frame_at_canonical_time(canonical_a, u));
  return out;
}

}  // namespace motionsim::testing
