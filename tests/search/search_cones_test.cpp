// The joint cones (docs/search.md, "joint_cones"): every frame of a segment
// lies inside its cone, and the block bound is at least the exact best |dot|
// over each window, for the build that runs here and the portable one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "band_columns.h"
#include "motionsim/core/error.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"
#include "warp/dtw_band.h"

namespace motionsim {
namespace {

// Unit quaternions (w, x, y, z): a random walk of `frames` steps of size
// `step` per joint, with every third frame of odd joints sign-flipped.
std::vector<double> walk(std::mt19937_64& rng, int frames, int joints, double step) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> out(static_cast<std::size_t>(frames) * joints * 4);
  for (int q = 0; q < joints; ++q) {
    double v[4] = {normal(rng), normal(rng), normal(rng), normal(rng)};
    for (int f = 0; f < frames; ++f) {
      for (double& c : v) c += step * normal(rng);
      const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      const double sign = q % 2 == 1 && f % 3 == 0 ? -1.0 : 1.0;
      for (int c = 0; c < 4; ++c) {
        out[(static_cast<std::size_t>(f) * joints + q) * 4 + c] = sign * v[c] / norm;
      }
    }
  }
  return out;
}

TEST(SearchCones, EveryFrameIsInsideItsCone) {
  std::mt19937_64 rng(41);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int joints = 1 + trial % 5;
    const int frames = 1 + trial % 37;
    const int length = 1 + trial % 16;
    const double step = trial % 4 == 0 ? 0.0 : trial % 4 == 1 ? 1e-7 : trial % 4 == 2 ? 0.05 : 1.0;
    const std::vector<double> wxyz = walk(rng, frames, joints, step);
    const std::vector<double> prepared =
        detail::prepared_values(wxyz, frames, joints, DtwCost::kAngular);
    std::vector<double> cones;
    detail::append_cones(prepared.data(), frames, joints, length, cones);
    ASSERT_EQ(cones.size(), static_cast<std::size_t>(detail::cone_count(frames, length)) * joints *
                                detail::kConeWidth);
    for (int f = 0; f < frames; ++f) {
      for (int q = 0; q < joints; ++q) {
        const double* c =
            cones.data() + (static_cast<std::size_t>(f / length) * joints + q) * detail::kConeWidth;
        const double* p = prepared.data() + (static_cast<std::size_t>(f) * joints + q) * 4;
        const double norm = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
        const double dot = std::fabs(c[0] * p[0] + c[1] * p[1] + c[2] * p[2] + c[3] * p[3]) / norm;
        ASSERT_GE(dot, c[4]) << trial << " " << f << " " << q;  // theta(c, p) <= rho
        ASSERT_GE(c[4], 0.0);
        ASSERT_GE(c[5], std::sqrt(std::max(0.0, 1.0 - c[4] * c[4])));  // sin at least
        ASSERT_EQ(c[4], static_cast<float>(c[4]));                     // stored as floats
        ASSERT_EQ(c[0], static_cast<float>(c[0]));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST(SearchCones, BlockBoundIsAtLeastTheBestDotInTheWindow) {
  std::mt19937_64 rng(43);
  std::normal_distribution<double> normal(0.0, 1.0);
  int checked = 0;
  int tight = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const int joints = 1 + trial % 8;
    const int m = 5 + trial % 50;
    const int n = 3 + (trial * 7) % 60;
    const int length = 1 + trial % 12;
    const std::optional<double> band =
        trial % 3 == 0 ? std::nullopt : std::optional<double>(0.1 + 0.1 * (trial % 3));
    detail::DtwBand geometry;
    try {
      geometry = detail::make_dtw_band(m, n, band, DtwOptions{}.max_cells);
    } catch (const Error&) {
      continue;
    }
    const double step = trial % 3 == 0 ? 1e-7 : trial % 3 == 1 ? 0.03 : 0.5;
    const std::vector<double> lwxyz = walk(rng, m, joints, step);
    // The query: the library's frames (near-identical, sign-flipped or
    // slightly moved) or anywhere.
    std::vector<double> qwxyz(static_cast<std::size_t>(n) * joints * 4);
    for (int j = 0; j < n; ++j) {
      for (int q = 0; q < joints; ++q) {
        const std::size_t src = (static_cast<std::size_t>(std::min(j, m - 1)) * joints + q) * 4;
        const int kind = (j + q + trial) % 4;
        for (int c = 0; c < 4; ++c) {
          const double v = lwxyz[src + c];
          qwxyz[(static_cast<std::size_t>(j) * joints + q) * 4 + c] = kind == 0   ? v
                                                                      : kind == 1 ? -v
                                                                      : kind == 2
                                                                          ? v + 1e-4 * normal(rng)
                                                                          : normal(rng);
        }
      }
    }
    const std::vector<double> library =
        detail::prepared_values(lwxyz, m, joints, DtwCost::kAngular);
    std::vector<double> cones;
    detail::append_cones(library.data(), m, joints, length, cones);
    const std::vector<float> cones_f(cones.begin(), cones.end());
    ClipView view;
    view.frame_count = n;
    view.joint_count = joints;
    std::vector<double> positions(static_cast<std::size_t>(n) * joints * 3, 0.0);
    view.rotations = qwxyz;
    view.positions = positions;
    const detail::PreparedQuery prepared(view, DtwCost::kAngular);
    const auto [row_lo, row_hi] = testing::band_columns(geometry, m, n);
    std::vector<double> fast(static_cast<std::size_t>(joints) * detail::kJointBlock);
    std::vector<double> portable(fast.size());
    for (int j0 = 0; j0 < n; j0 += detail::kJointBlock) {
      const int count = std::min(detail::kJointBlock, n - j0);
      detail::cone_best_block(cones.data(), cones_f.data(), joints, prepared.component_major.data(),
                              prepared.stride, prepared.component_major_f.data(), prepared.stride_f,
                              j0, count, row_lo.data(), row_hi.data(), length, fast.data());
      detail::cone_best_block_portable(cones.data(), joints, prepared.component_major.data(),
                                       prepared.stride, j0, count, row_lo.data(), row_hi.data(),
                                       length, portable.data());
      for (int l = 0; l < count; ++l) {
        const int j = j0 + l;
        for (int q = 0; q < joints; ++q) {
          double exact = 0.0;  // the best |dot| over the window W(j), in double
          for (int i = row_lo[j]; i <= row_hi[j]; ++i) {
            const double* p = library.data() + (static_cast<std::size_t>(i) * joints + q) * 4;
            const double* r =
                prepared.prepared.data() + (static_cast<std::size_t>(j) * joints + q) * 4;
            exact =
                std::max(exact, std::fabs(p[0] * r[0] + p[1] * r[1] + p[2] * r[2] + p[3] * r[3]));
          }
          const std::size_t at = static_cast<std::size_t>(q) * detail::kJointBlock + l;
          ASSERT_GE(fast[at], exact) << trial << " " << j << " " << q;
          ASSERT_GE(portable[at], exact) << trial << " " << j << " " << q;
          // One-frame cones hold their frame exactly: the bound is the
          // best dot up to the slacks (and 1e-6 more for the radius of a
          // frame against itself, acos near 1).
          if (length == 1) {
            ASSERT_LE(portable[at], exact + 2e-3) << trial << " " << j << " " << q;
            ++tight;
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 20000);
  EXPECT_GT(tight, 500);
}

}  // namespace
}  // namespace motionsim
