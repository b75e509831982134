// Stage 4 for positions in single precision (search_position_bounds.cpp):
// its bound never exceeds the exact per-joint minimum distance over each
// window (computed here in long double from the double values), for the
// build that runs here and the portable one; and the search with it returns
// the brute force's top k, including coordinates too large for float squares.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "band_columns.h"
#include "motionsim/core/error.h"
#include "motionsim/search/search.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"
#include "search_test_support.h"
#include "warp/dtw_band.h"

namespace motionsim {
namespace {

using testing::random_clip;
using testing::views;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The query laid out as stage 4 reads it: float, component-major, row
// stride a multiple of kJointBlock.
std::vector<float> query_floats(const std::vector<double>& query, int n, int joints,
                                std::size_t stride) {
  std::vector<float> out(stride * joints * 3, 0.0f);
  for (int j = 0; j < n; ++j) {
    for (int v = 0; v < joints * 3; ++v)
      out[v * stride + j] = static_cast<float>(query[static_cast<std::size_t>(j) * joints * 3 + v]);
  }
  return out;
}

double largest_component(const std::vector<double>& values) {
  double m = 0.0;
  for (double v : values) m = std::max(m, std::fabs(v));
  return m;
}

TEST(PositionBounds, FloatBlockBoundNeverExceedsTheExactMinimumAndIsTight) {
  std::mt19937_64 rng(41);
  std::normal_distribution<double> normal(0.0, 1.0);
  int checked = 0;
  int near_zero = 0;  // exact minimum below 1e-6 of the magnitude: identical or near points
  for (int trial = 0; trial < 240; ++trial) {
    const int joints = 1 + trial % 9;
    const int m = 3 + (trial * 5) % 70;
    const int n = 2 + (trial * 7) % 75;
    const std::optional<double> band =
        trial % 3 == 0 ? std::nullopt : std::optional<double>(0.05 + 0.1 * (trial % 4));
    detail::DtwBand geometry;
    try {
      geometry = detail::make_dtw_band(m, n, band, DtwOptions{}.max_cells);
    } catch (const Error&) {
      continue;
    }
    // Coordinates in metres, centimetres, far from the origin, tiny, or huge
    // (but below kFloatPositionLimit).
    const double scales[] = {1.0, 100.0, 1e-3, 1e4, 1e12};
    const double offsets[] = {0.0, 0.0, 0.0, 1e5, -3e13};
    const double scale = scales[trial % 5];
    const double offset = offsets[trial % 5];
    std::vector<double> query;
    for (int k = 0; k < n * joints * 3; ++k) query.push_back(offset + scale * normal(rng));
    // Library frames equal to a query frame, within 1e-7 of one, or anywhere.
    std::vector<double> library;
    for (int i = 0; i < m; ++i) {
      for (int q = 0; q < joints; ++q) {
        const std::size_t src = (static_cast<std::size_t>(std::min(i, n - 1)) * joints + q) * 3;
        const int kind = (i + q + trial) % 3;
        for (int c = 0; c < 3; ++c) {
          const double x = kind == 0   ? query[src + c]
                           : kind == 1 ? query[src + c] * (1.0 + 1e-7 * normal(rng))
                                       : offset + scale * normal(rng);
          library.push_back(x);
        }
      }
    }
    const std::size_t stride = (static_cast<std::size_t>(n) + detail::kJointBlock - 1) /
                               detail::kJointBlock * detail::kJointBlock;
    const std::vector<float> columns = query_floats(query, n, joints, stride);
    const std::vector<float> library_f(library.begin(), library.end());
    const double magnitude = largest_component(library) + largest_component(query);
    const auto [row_lo, row_hi] = testing::band_columns(geometry, m, n);
    std::vector<double> fast(static_cast<std::size_t>(joints) * detail::kJointBlock);
    std::vector<double> portable(fast.size());
    double sums[detail::kJointBlock];
    for (int j0 = 0; j0 < n; j0 += detail::kJointBlock) {
      const int count = std::min(detail::kJointBlock, n - j0);
      const int r0 = row_lo[j0];
      const int r1 = row_hi[j0 + count - 1];
      detail::position_best_block(library_f.data(), joints, columns.data(), stride, j0, count, r0,
                                  r1, geometry.lo.data(), geometry.hi.data(), fast.data());
      detail::position_best_block_portable(library_f.data(), joints, columns.data(), stride, j0,
                                           count, r0, r1, geometry.lo.data(), geometry.hi.data(),
                                           portable.data());
      // The block's column terms are the per-joint bounds summed in joint order.
      detail::position_block_bounds(fast.data(), joints, magnitude, sums);
      for (int l = 0; l < count; ++l) {
        double sum = 0.0;
        for (int q = 0; q < joints; ++q) {
          sum += detail::position_joint_lower_bound(fast[q * detail::kJointBlock + l], magnitude);
        }
        ASSERT_EQ(sums[l], sum) << trial << " " << j0 + l;
      }
      for (int l = 0; l < count; ++l) {
        const int j = j0 + l;
        for (int q = 0; q < joints; ++q) {
          long double exact = kInf;  // the least distance over the band's rows of column j
          for (int i = row_lo[j]; i <= row_hi[j]; ++i) {
            if (j < geometry.lo[i] || j > geometry.hi[i]) continue;
            const double* p = library.data() + (static_cast<std::size_t>(i) * joints + q) * 3;
            const double* r = query.data() + (static_cast<std::size_t>(j) * joints + q) * 3;
            long double s = 0.0L;
            for (int c = 0; c < 3; ++c) {
              const long double d = static_cast<long double>(p[c]) - r[c];
              s += d * d;
            }
            exact = std::min(exact, std::sqrt(s));
          }
          const std::size_t at = static_cast<std::size_t>(q) * detail::kJointBlock + l;
          const double lower_fast = detail::position_joint_lower_bound(fast[at], magnitude);
          const double lower_portable = detail::position_joint_lower_bound(portable[at], magnitude);
          ASSERT_LE(lower_fast, exact) << trial << " " << j << " " << q;
          ASSERT_LE(lower_portable, exact) << trial << " " << j << " " << q;
          ASSERT_GE(lower_fast, 0.0);
          // Tight: within a few float roundings of the exact minimum.
          const double tolerance = 1e-6 * static_cast<double>(exact) + 1e-6 * magnitude;
          ASSERT_GE(lower_fast, exact - tolerance) << trial << " " << j << " " << q;
          ASSERT_GE(lower_portable, exact - tolerance) << trial << " " << j << " " << q;
          if (exact < 1e-6 * magnitude) ++near_zero;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 20000);
  EXPECT_GT(near_zero, 1000);
}

// Stage 5's cheap cells: at most the exact cell cost sum_q |x_q - y_q| of
// the double values (long double here), within about 1e-4 of it, for the
// build that runs here and the portable one; nothing outside lo..hi written.
TEST(PositionBounds, CellBoundRowNeverExceedsTheExactCellAndIsTight) {
  std::mt19937_64 rng(47);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 1 << 30);
  int checked = 0;
  int near_zero = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int joints = 1 + trial % 31;
    const int n = 1 + pick(rng) % 90;
    const double scales[] = {1.0, 100.0, 1e-3, 1e4, 1e12};
    const double offsets[] = {0.0, 0.0, 0.0, 1e5, -3e13};
    const double scale = scales[trial % 5];
    const double offset = offsets[trial % 5];
    std::vector<double> query;
    for (int k = 0; k < n * joints * 3; ++k) query.push_back(offset + scale * normal(rng));
    // The library frame: query frame `near`, within 1e-7 of it (per joint), or anywhere.
    const int near = pick(rng) % n;
    std::vector<double> frame;
    for (int q = 0; q < joints; ++q) {
      // Every joint equal, or near, in half the trials.
      const int kind = trial % 4 < 2 ? trial % 4 : (q + trial) % 3;
      for (int c = 0; c < 3; ++c) {
        const double y = query[(static_cast<std::size_t>(near) * joints + q) * 3 + c];
        frame.push_back(kind == 0   ? y
                        : kind == 1 ? y * (1.0 + 1e-7 * normal(rng))
                                    : offset + scale * normal(rng));
      }
    }
    const std::size_t stride = (static_cast<std::size_t>(n) + detail::kJointBlock - 1) /
                               detail::kJointBlock * detail::kJointBlock;
    const std::vector<float> columns = query_floats(query, n, joints, stride);
    const std::vector<float> frame_f(frame.begin(), frame.end());
    const double magnitude = largest_component(frame) + largest_component(query);
    const int lo = pick(rng) % (near + 1);
    const int hi = trial % 2 ? n - 1 : lo + pick(rng) % (n - lo);
    std::vector<double> fast(n + 2, -1.0), portable(n + 2, -1.0);
    detail::position_cell_bound_row(frame_f.data(), columns.data(), stride, joints, lo, hi,
                                    magnitude, fast.data() + 1);
    detail::position_cell_bound_row_portable(frame_f.data(), columns.data(), stride, joints, lo, hi,
                                             magnitude, portable.data() + 1);
    for (int k = hi - lo + 1; k < n + 1; ++k) {
      ASSERT_EQ(fast[k + 1], -1.0) << trial << " wrote past hi";
      ASSERT_EQ(portable[k + 1], -1.0) << trial << " wrote past hi";
    }
    ASSERT_EQ(fast[0], -1.0);
    for (int j = lo; j <= hi; ++j) {
      long double exact = 0.0L;
      long double largest = 0.0L;  // the largest joint term
      for (int q = 0; q < joints; ++q) {
        long double s = 0.0L;
        for (int c = 0; c < 3; ++c) {
          const long double d = static_cast<long double>(frame[q * 3 + c]) -
                                query[(static_cast<std::size_t>(j) * joints + q) * 3 + c];
          s += d * d;
        }
        exact += std::sqrt(s);
        largest = std::max(largest, std::sqrt(s));
      }
      const double f = fast[j - lo + 1];
      const double p = portable[j - lo + 1];
      ASSERT_LE(f, exact) << trial << " column " << j;
      ASSERT_LE(p, exact) << trial << " column " << j;
      ASSERT_GE(f, 0.0);
      const double tolerance = 1.2e-4 * static_cast<double>(exact) + 1e-6 * joints * magnitude;
      ASSERT_GE(f, exact - tolerance) << trial << " column " << j;
      ASSERT_GE(p, exact - tolerance) << trial << " column " << j;
      if (exact < 1e-6 * magnitude) ++near_zero;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
  EXPECT_GT(near_zero, 100);
}

// The library rows' float copy and their magnitude, at every length (the
// AVX-512 build's eight-value chunks and its tail).
TEST(PositionBounds, PositionsToFloatRoundsAndFindsTheLargestMagnitude) {
  std::mt19937_64 rng(53);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t count = 0; count < 40; ++count) {
    std::vector<double> values;
    for (std::size_t k = 0; k < count; ++k) values.push_back(100.0 * normal(rng));
    if (count > 3) values[count / 2] = -1e6;  // the largest |x| is a negative value
    std::vector<float> out(count + 1, -7.0f);
    const double largest = detail::positions_to_float(values.data(), count, out.data());
    EXPECT_EQ(largest, count > 3 ? 1e6 : largest_component(values)) << count;
    for (std::size_t k = 0; k < count; ++k) EXPECT_EQ(out[k], static_cast<float>(values[k]));
    EXPECT_EQ(out[count], -7.0f) << count << " wrote past the end";
  }
}

TEST(PositionBounds, MarginHandValues) {
  // sqrt(4 (1 - 2^-20)) - 1e-20 at magnitude 0, and nothing below zero.
  EXPECT_DOUBLE_EQ(detail::position_joint_lower_bound(4.0, 0.0), 2.0 * std::sqrt(1.0 - 0x1p-20));
  EXPECT_LT(detail::position_joint_lower_bound(4.0, 0.0), 2.0);
  EXPECT_EQ(detail::position_joint_lower_bound(0.0, 100.0), 0.0);
  EXPECT_EQ(detail::position_joint_lower_bound(1e-12, 100.0), 0.0);  // inside the rounding
  // 1 m apart at 100 m from the origin: lowered by 1.1e-7 * 200 m.
  EXPECT_NEAR(detail::position_joint_lower_bound(1.0, 200.0),
              std::sqrt(1.0 - 0x1p-20) - 1.1e-7 * 200.0, 1e-15);
  EXPECT_EQ(detail::position_joint_lower_bound(kInf, 1.0), kInf);
}

// The brute force in the test's own words: every clip's distance, sorted.
std::vector<std::pair<double, int>> position_ranking(const std::vector<ClipView>& lib,
                                                     const ClipView& query,
                                                     std::optional<double> band) {
  std::vector<std::pair<double, int>> out;
  for (int c = 0; c < static_cast<int>(lib.size()); ++c) {
    try {
      out.push_back({clip_distance(lib[c], query, DtwCost::kPosition, band), c});
    } catch (const Error&) {
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Far from the origin, huge (the double fallback, for the query or for some
// library clips only), and near copies of the query: the top k is the brute
// force's.
TEST(PositionBounds, SearchIsTheBruteForceAtAnyCoordinateMagnitude) {
  std::mt19937_64 rng(43);
  std::uniform_int_distribution<int> length(20, 60);
  int checked = 0;
  for (const double offset : {0.0, 1e6, 1e17}) {
    for (const bool huge_clips : {false, true}) {
      std::vector<ClipFeatures> library;
      for (int c = 0; c < 40; ++c)
        library.push_back(random_clip(rng, length(rng), 3, "c" + std::to_string(c)));
      for (int d = 0; d < 4; ++d) {
        ClipFeatures copy = library[5];
        copy.name = "dup" + std::to_string(d);
        std::normal_distribution<double> noise(0.0, 0.01 * d);
        for (double& v : copy.positions) v += noise(rng);
        library.push_back(copy);
      }
      for (std::size_t c = 0; c < library.size(); ++c) {
        // Some clips (not the query, clip 5) so far out that float squares overflow.
        const double shift = huge_clips && c % 4 == 2 ? 1e20 : offset;
        for (double& v : library[c].positions) v += shift;
      }
      const std::vector<ClipView> lib = views(library);
      const ClipView query = lib[5];
      for (std::optional<double> band : {std::optional<double>{}, std::optional<double>{0.2}}) {
        const auto expected = position_ranking(lib, query, band);
        for (int k : {1, 5}) {
          SearchOptions options;
          options.k = k;
          options.by = DtwCost::kPosition;
          options.band = band;
          options.threads = 1;
          const SearchResult pruned = search_library(query, lib, options);
          ASSERT_EQ(pruned.matches.size(), std::min<std::size_t>(k, expected.size()));
          for (std::size_t r = 0; r < pruned.matches.size(); ++r) {
            EXPECT_EQ(pruned.matches[r].clip, expected[r].second)
                << offset << " " << huge_clips << " rank " << r << " k " << k;
            EXPECT_EQ(pruned.matches[r].distance, expected[r].first);
          }
          ++checked;
        }
      }
      // Each cascade bound of every clip is at most its distance.
      for (int c = 0; c < static_cast<int>(lib.size()); c += 3) {
        double exact = 0.0;
        try {
          exact = clip_distance(lib[c], query, DtwCost::kPosition, 0.2);
        } catch (const Error&) {
          continue;  // no path inside this band
        }
        for (double b : detail::clip_mode_bounds(query, lib[c], DtwCost::kPosition, 0.2))
          ASSERT_LE(b, exact) << offset << " " << huge_clips << " clip " << c;
      }
    }
  }
  EXPECT_EQ(checked, 3 * 2 * 2 * 2);
}

}  // namespace
}  // namespace motionsim
