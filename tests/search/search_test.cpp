#include "motionsim/search/search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "band_columns.h"
#include "motionsim/core/error.h"
#include "motionsim/distance/distance.h"
#include "motionsim/metrics/pair_scorer.h"
#include "motionsim/search/search_summaries.h"
#include "search/search_bounds.h"
#include "search/search_engine.h"
#include "search_test_support.h"
#include "warp/dtw_band.h"
#include "warp/dtw_cost.h"

namespace motionsim {
namespace {

using testing::random_clip;
using testing::views;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// The cost rows from feature arrays are DtwCostTable's rows, bit for bit.

TEST(SearchCost, TargetColumnsGiveTheCostTablesRows) {
  const testing::SynthLibrary lib = testing::synth_library(2, 1, 40);
  const Motion& a = lib.takes[0].motion;
  const Motion& b = lib.takes[1].motion;
  const JointPairing pairing = pair_joints(a.skeleton(), b.skeleton(), {});
  for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
    const detail::DtwCostTable table(a, b, pairing, cost);
    const ClipView va = lib.features[0].view();
    const ClipView vb = lib.features[1].view();
    const detail::DtwTargetColumns columns(cost == DtwCost::kAngular ? vb.rotations : vb.positions,
                                           vb.frame_count, vb.joint_count, cost);
    const std::vector<double> prepared = detail::prepared_values(va, cost);
    std::vector<double> expected(b.frame_count()), actual(b.frame_count());
    for (int i = 0; i < a.frame_count(); ++i) {
      table.fill_row(i, 0, b.frame_count() - 1, expected.data());
      columns.fill_row(prepared.data() + static_cast<std::size_t>(i) * columns.input_width(), 0,
                       b.frame_count() - 1, actual.data());
      for (int j = 0; j < b.frame_count(); ++j) ASSERT_EQ(actual[j], expected[j]) << i << "," << j;
    }
  }
}

// ---------------------------------------------------------------------------
// Bounds: never above the exact value, on random data.

// A random point of the box spanned by `points` (as the bound sees them).
TEST(SearchBounds, ValueAndBoxBoundsNeverExceedTheTerm) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    // A cloud of nearby quaternions (one hemisphere) and positions.
    const Eigen::Quaterniond centre =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    const double spread = trial % 4 == 0 ? 1e-9 : 0.5 * unit(rng);
    std::vector<Eigen::Quaterniond> cloud;
    for (int p = 0; p < 6; ++p) {
      Eigen::Quaterniond q(centre.w() + spread * normal(rng), centre.x() + spread * normal(rng),
                           centre.y() + spread * normal(rng), centre.z() + spread * normal(rng));
      q.normalize();
      if (q.coeffs().dot(centre.coeffs()) < 0) q.coeffs() *= -1.0;
      cloud.push_back(q);
    }
    std::vector<double> prepared;
    for (const auto& q : cloud) {
      const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
      double out[4];
      detail::prepare_cost_input(wxyz, 1, DtwCost::kAngular, out);
      prepared.insert(prepared.end(), out, out + 4);
    }
    std::vector<double> box;
    detail::append_box(prepared.data(), 0, 5, 1, 4, box);
    // The query: near the cloud, or anywhere, or exactly a cloud member (distance 0).
    Eigen::Quaterniond query =
        trial % 3 == 0
            ? cloud[trial % 6]
            : Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    if (trial % 2 == 0) query.coeffs() *= -1.0;
    const double qwxyz[4] = {query.w(), query.x(), query.y(), query.z()};
    double qprep[4];
    detail::prepare_cost_input(qwxyz, 1, DtwCost::kAngular, qprep);
    std::vector<double> qbox;
    detail::append_box(qprep, 0, 0, 1, 4, qbox);
    const double value_bound = detail::value_box_bound(qprep, box.data(), DtwCost::kAngular);
    const double box_bound = detail::box_box_bound(qbox.data(), box.data(), DtwCost::kAngular);
    EXPECT_LE(box_bound, value_bound + 1e-15);
    const detail::DtwTargetColumns columns(std::span<const double>(qwxyz, 4), 1, 1,
                                           DtwCost::kAngular);
    for (int p = 0; p < 6; ++p) {
      const double exact = angular_distance(cloud[p], query);  // the score's term
      double cell = 0.0;                                       // the DTW cost's term
      columns.fill_row(prepared.data() + 4 * p, 0, 0, &cell);
      ASSERT_LE(value_bound, exact) << trial;
      ASSERT_LE(value_bound, cell) << trial;
      ASSERT_LE(box_bound, exact) << trial;
      // The column-minima stage lowers a cell by this much to bound the score.
      ASSERT_LE(cell - detail::kAngularCellSlack, exact) << trial;
      ++checked;
    }
    // Positions.
    std::vector<double> points;
    for (int p = 0; p < 6; ++p) {
      for (int c = 0; c < 3; ++c) points.push_back(10 * normal(rng));
    }
    std::vector<double> pbox;
    detail::append_box(points.data(), 0, 5, 1, 3, pbox);
    const double x[3] = {points[3 * (trial % 6)] + (trial % 5 == 0 ? 0.0 : 5 * normal(rng)),
                         10 * normal(rng), 10 * normal(rng)};
    std::vector<double> xbox;
    detail::append_box(x, 0, 0, 1, 3, xbox);
    const double pos_bound = detail::value_box_bound(x, pbox.data(), DtwCost::kPosition);
    EXPECT_LE(detail::box_box_bound(xbox.data(), pbox.data(), DtwCost::kPosition),
              pos_bound + 1e-12);
    for (int p = 0; p < 6; ++p) {
      const Eigen::Vector3d a(points[3 * p], points[3 * p + 1], points[3 * p + 2]);
      ASSERT_LE(pos_bound, (a - Eigen::Vector3d(x[0], x[1], x[2])).norm() * (1 + 1e-15)) << trial;
    }
  }
  EXPECT_EQ(checked, 24000);
}

// The column-minima stage's cell bound: at most the score's term of every
// pair (the row kernel as the engine runs it, and the scalar form), and
// tight (within the shrink and the dropped series terms).
TEST(SearchBounds, CellBoundNeverExceedsTheTermAndIsTight) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int joints = 1 + trial % 9;
    const int frames = 1 + trial % 37;  // query columns, including partial vectors of 8
    // Library frame: one random quaternion per joint, not exactly unit.
    std::vector<Eigen::Quaterniond> lib(joints);
    for (auto& q : lib) q = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng));
    std::vector<double> wxyz, input(4 * joints);
    for (const auto& q : lib) wxyz.insert(wxyz.end(), {q.w(), q.x(), q.y(), q.z()});
    detail::normalize_for_bounds(wxyz.data(), joints, input.data());
    // Query frames: copies (distance 0), near copies, sign flips, anything.
    std::vector<Eigen::Quaterniond> query(static_cast<std::size_t>(frames) * joints);
    for (int j = 0; j < frames; ++j) {
      for (int q = 0; q < joints; ++q) {
        const Eigen::Quaterniond& p = lib[q];
        const double spread = (j + q) % 4 == 0   ? 0.0
                              : (j + q) % 4 == 1 ? 1e-7
                              : (j + q) % 4 == 2 ? 0.05
                                                 : 1.0;
        Eigen::Quaterniond r(p.w() + spread * normal(rng), p.x() + spread * normal(rng),
                             p.y() + spread * normal(rng), p.z() + spread * normal(rng));
        if ((j + trial) % 2) r.coeffs() *= -1.0;
        query[static_cast<std::size_t>(j) * joints + q] = r;
      }
    }
    std::vector<double> qwxyz;
    for (const auto& r : query) qwxyz.insert(qwxyz.end(), {r.w(), r.x(), r.y(), r.z()});
    ClipView view;
    view.frame_count = frames;
    view.joint_count = joints;
    std::vector<double> positions(static_cast<std::size_t>(frames) * joints * 3, 0.0);
    view.rotations = qwxyz;
    view.positions = positions;
    const detail::PreparedQuery prepared(view, DtwCost::kAngular);
    const int lo = trial % 3 == 0 ? 0 : std::min(frames - 1, trial % 5);
    const int hi = frames - 1 - (trial % 2 == 0 ? 0 : std::min(frames - 1 - lo, trial % 4));
    std::vector<double> column_min(frames, kInf), portable(frames, kInf);
    detail::angular_cell_bound_row(input.data(), prepared.component_major.data(), prepared.stride,
                                   joints, lo, hi, column_min.data());
    detail::angular_cell_bound_row_portable(input.data(), prepared.component_major.data(),
                                            prepared.stride, joints, lo, hi, portable.data());
    for (int j = 0; j < frames; ++j) {
      if (j < lo || j > hi) {
        ASSERT_EQ(column_min[j], kInf) << trial << " column " << j << " outside lo..hi was written";
        ASSERT_EQ(portable[j], kInf) << trial << " column " << j << " outside lo..hi was written";
        continue;
      }
      double exact = 0.0;
      double scalar = 0.0;
      for (int q = 0; q < joints; ++q) {
        const Eigen::Quaterniond a = lib[q].normalized();
        const Eigen::Quaterniond b = query[static_cast<std::size_t>(j) * joints + q].normalized();
        const double term = angular_distance(a, b);  // the score's term
        exact += term;
        const double* v = input.data() + 4 * q;
        const double* r = prepared.prepared.data() + (static_cast<std::size_t>(j) * joints + q) * 4;
        const double bound = detail::angle_lower_bound(
            std::fabs(v[0] * r[0] + v[1] * r[1] + v[2] * r[2] + v[3] * r[3]));
        ASSERT_LE(bound, term) << trial << " " << j << " " << q;
        // Tight: the shrink, the series' dropped terms (at most 1.1% of the
        // angle, at 180 degrees), and the dot's slack near 0.
        ASSERT_GE(bound, term * (1 - 1.2e-2) - 1e-6) << trial << " " << j << " " << q;
        scalar += bound;
      }
      ASSERT_LE(column_min[j], exact) << trial << " column " << j;
      ASSERT_LE(portable[j], exact) << trial << " column " << j;
      ASSERT_GE(column_min[j], scalar * (1 - 2e-4) - 1e-6 * joints) << trial << " column " << j;
      ASSERT_GE(portable[j], scalar * (1 - 2e-4) - 1e-6 * joints) << trial << " column " << j;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

// The single-precision per-joint stage: each block maximum is within
// kFloatDotSlack of the double maximum over the band's rows, for the build
// that runs here and the portable one.
TEST(SearchBounds, FloatJointBestIsWithinItsSlack) {
  std::mt19937_64 rng(29);
  std::normal_distribution<double> normal(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int joints = 1 + trial % 8;
    const int m = 5 + trial % 50;
    const int n = 3 + (trial * 7) % 60;
    const std::optional<double> band =
        trial % 3 == 0 ? std::nullopt : std::optional<double>(0.1 + 0.1 * (trial % 3));
    detail::DtwBand geometry;
    try {
      geometry = detail::make_dtw_band(m, n, band, DtwOptions{}.max_cells);
    } catch (const Error&) {
      continue;
    }
    // Library frames near the query's (|dot| near 1) or anywhere.
    std::vector<double> qwxyz, lwxyz;
    for (int k = 0; k < n * joints; ++k) {
      for (int c = 0; c < 4; ++c) qwxyz.push_back(normal(rng));
    }
    for (int i = 0; i < m; ++i) {
      for (int q = 0; q < joints; ++q) {
        const std::size_t src = (static_cast<std::size_t>(std::min(i, n - 1)) * joints + q) * 4;
        const double spread = (i + q) % 3 == 0 ? 0.0 : (i + q) % 3 == 1 ? 1e-6 : 1.0;
        for (int c = 0; c < 4; ++c)
          lwxyz.push_back((spread == 1.0 ? 0.0 : qwxyz[src + c]) + spread * normal(rng));
      }
    }
    std::vector<double> library(lwxyz.size()), query(qwxyz.size());
    detail::normalize_for_bounds(lwxyz.data(), lwxyz.size() / 4, library.data());
    detail::normalize_for_bounds(qwxyz.data(), qwxyz.size() / 4, query.data());
    ClipView view;
    view.frame_count = n;
    view.joint_count = joints;
    std::vector<double> positions(static_cast<std::size_t>(n) * joints * 3, 0.0);
    view.rotations = qwxyz;
    view.positions = positions;
    const detail::PreparedQuery prepared(view, DtwCost::kAngular);
    std::vector<float> library_f(library.begin(), library.end());
    const auto [row_lo, row_hi] = testing::band_columns(geometry, m, n);
    std::vector<double> fast(static_cast<std::size_t>(joints) * detail::kJointBlock);
    std::vector<double> portable(fast.size());
    for (int j0 = 0; j0 < n; j0 += detail::kJointBlock) {
      const int count = std::min(detail::kJointBlock, n - j0);
      const int r0 = row_lo[j0];
      const int r1 = row_hi[j0 + count - 1];
      detail::joint_best_block(library_f.data(), joints, prepared.component_major_f.data(),
                               prepared.stride_f, j0, count, r0, r1, geometry.lo.data(),
                               geometry.hi.data(), fast.data());
      detail::joint_best_block_portable(library_f.data(), joints, prepared.component_major_f.data(),
                                        prepared.stride_f, j0, count, r0, r1, geometry.lo.data(),
                                        geometry.hi.data(), portable.data());
      for (int l = 0; l < count; ++l) {
        const int j = j0 + l;
        for (int q = 0; q < joints; ++q) {
          double exact = 0.0;  // the double maximum over the band's rows of column j
          for (int i = row_lo[j]; i <= row_hi[j]; ++i) {
            const double* p = library.data() + (static_cast<std::size_t>(i) * joints + q) * 4;
            const double* r =
                prepared.prepared.data() + (static_cast<std::size_t>(j) * joints + q) * 4;
            exact =
                std::max(exact, std::fabs(p[0] * r[0] + p[1] * r[1] + p[2] * r[2] + p[3] * r[3]));
          }
          const std::size_t at = static_cast<std::size_t>(q) * detail::kJointBlock + l;
          ASSERT_LE(exact, fast[at] + detail::kFloatDotSlack) << trial << " " << j << " " << q;
          ASSERT_LE(exact, portable[at] + detail::kFloatDotSlack) << trial << " " << j << " " << q;
          ASSERT_GE(exact, fast[at] - detail::kFloatDotSlack) << trial << " " << j << " " << q;
          ASSERT_GE(exact, portable[at] - detail::kFloatDotSlack) << trial << " " << j << " " << q;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 5000);
}

// Stage 5's row pass (both builds): the column minima exactly, and the
// monotone path bound equal (up to summation order) to the least sum of
// max(cell, column bound) over every monotone choice of one row per column,
// computed column by column here (the kernel goes row by row).
TEST(SearchBounds, BandRowPathIsTheLeastMonotoneSum) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> value(0.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int m = 2 + trial % 37;
    const int n = 2 + (trial * 7) % 41;
    const std::optional<double> band =
        trial % 3 == 0 ? std::nullopt : std::optional<double>(0.1 * (trial % 3));
    detail::DtwBand b;
    try {
      b = detail::make_dtw_band(m, n, band, std::int64_t{1} << 30);
    } catch (const Error&) {
      continue;  // no path inside the band
    }
    std::vector<double> cells(static_cast<std::size_t>(b.cells)), column_bound(n);
    for (double& c : cells) c = trial % 5 == 0 ? std::floor(value(rng)) : value(rng);
    for (double& c : column_bound) c = value(rng) * 0.5;
    std::vector<double> min_a(n, kInf), min_b(n, kInf), path_a(n, kInf), path_b(n, kInf);
    for (int i = 0; i < m; ++i) {
      const double* row = cells.data() + b.offset[i];
      detail::take_band_row(i, b.lo[i], b.hi[i], row, column_bound.data(), min_a.data(),
                            path_a.data());
      detail::take_band_row_portable(i, b.lo[i], b.hi[i], row, column_bound.data(), min_b.data(),
                                     path_b.data());
    }
    // Column by column: best[i] = the least sum over columns 0..j with i(j) = i.
    auto cell = [&](int i, int j) {
      return std::max(cells[b.offset[i] + (j - b.lo[i])], column_bound[j]);
    };
    std::vector<double> best(m, kInf), next(m, kInf);
    best[0] = cell(0, 0);
    for (int j = 1; j < n; ++j) {
      double running = kInf;  // min of best[i'] over i' <= i
      for (int i = 0; i < m; ++i) {
        running = std::min(running, best[i]);
        next[i] = j >= b.lo[i] && j <= b.hi[i] ? cell(i, j) + running : kInf;
      }
      std::swap(best, next);
    }
    for (int j = 0; j < n; ++j) {
      double column = kInf;
      for (int i = 0; i < m; ++i)
        if (j >= b.lo[i] && j <= b.hi[i])
          column = std::min(column, cells[b.offset[i] + j - b.lo[i]]);
      ASSERT_EQ(min_a[j], column) << trial << " column " << j;
      ASSERT_EQ(min_b[j], column) << trial << " column " << j;
      ASSERT_NEAR(path_a[j], path_b[j], 1e-13 * path_b[j]) << trial << " column " << j;
    }
    const double least = *std::min_element(best.begin(), best.end());
    ASSERT_NEAR(path_a[n - 1], least, 1e-13 * least) << trial;
    ASSERT_NEAR(path_b[n - 1], least, 1e-13 * least) << trial;
  }
}

TEST(SearchBounds, CascadeNeverExceedsTheDistance) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> length(2, 70);
  int cases = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    const int joints = 1 + trial % 4;
    const double step = trial % 7 == 0 ? 0.005 : 0.1;
    ClipFeatures query = random_clip(rng, length(rng), joints, "q", step);
    // Half the time the library clip is a perturbed copy of the query: small distances.
    ClipFeatures clip =
        random_clip(rng, trial % 2 ? query.frame_count : length(rng), joints, "c", step);
    if (trial % 2 == 1) {
      clip = query;
      std::normal_distribution<double> noise(0.0, trial % 4 == 1 ? 0.0 : 1e-3);
      for (double& v : clip.rotations) v += noise(rng);
      for (double& v : clip.positions) v += noise(rng);
    }
    // Joint cones of 1 to 12 frames (0.1 s at 10 to 120 fps).
    const double rates[] = {120.0, 30.0, 10.0, 60.0};
    clip.fps = rates[(trial / 3) % 4];
    const std::optional<double> bands[] = {std::nullopt, 0.1, 0.3};
    for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
      const std::optional<double> band = bands[trial % 3];
      double exact = 0.0;
      try {
        exact = clip_distance(clip.view(), query.view(), cost, band);
      } catch (const Error&) {
        continue;  // no path inside this band
      }
      const std::vector<double> bounds =
          detail::clip_mode_bounds(query.view(), clip.view(), cost, band);
      ASSERT_EQ(bounds.size(), 6u);
      for (std::size_t s = 0; s < bounds.size(); ++s) {
        ASSERT_LE(bounds[s], exact)
            << "trial " << trial << " bound " << s << " cost " << dtw_cost_name(cost);
        ASSERT_GE(bounds[s], 0.0);
      }
      // Each stage includes the one before it (not the clip box, a different relaxation).
      EXPECT_LE(bounds[1], bounds[2] + 1e-15);
      EXPECT_LE(bounds[2], bounds[3] + 1e-15);
      EXPECT_LE(bounds[3], bounds[4] + 1e-15);
      EXPECT_LE(bounds[4], bounds[5] + 1e-15);
      ++cases;
    }
  }
  EXPECT_GT(cases, 2000);
}

TEST(SearchBounds, StoredSummariesAreTheComputedOnes) {
  std::mt19937_64 rng(3);
  const ClipFeatures clip = random_clip(rng, 37, 3, "c");
  const std::vector<NamedArray> arrays = search_summaries(clip.view());
  ASSERT_EQ(arrays.size(), 5u);
  EXPECT_TRUE(arrays[0].summary);
  EXPECT_TRUE(arrays[1].summary);
  EXPECT_TRUE(arrays[2].summary);  // segment boxes too: checked on open, not per clip
  EXPECT_TRUE(arrays[3].summary);
  EXPECT_TRUE(arrays[4].summary);  // the joint cones
  EXPECT_EQ(arrays[0].values.size(), 3u * 8);
  EXPECT_EQ(arrays[1].values.size(), 3u * 6);
  EXPECT_EQ(arrays[2].values.size(), 3u * 3 * 8);  // ceil(37 / 16) = 3 segments
  EXPECT_EQ(arrays[3].values.size(), 3u * 3 * 6);
  // Cones of round(0.1 s x 120 fps) = 12 frames: ceil(37 / 12) = 4.
  EXPECT_EQ(arrays[4].name, "search.v2.rot_cone");
  EXPECT_EQ(arrays[4].values.size(), 4u * 3 * 6);
  // Searching with the stored arrays or without them: the same result.
  std::vector<ClipFeatures> library;
  for (int c = 0; c < 12; ++c)
    library.push_back(random_clip(rng, 30 + c, 3, "c" + std::to_string(c)));
  std::vector<std::vector<NamedArray>> stored;
  for (const ClipFeatures& c : library) stored.push_back(search_summaries(c.view()));
  std::vector<ClipSummaries> summaries;
  for (const std::vector<NamedArray>& clip_arrays : stored)
    summaries.push_back(clip_summaries(clip_arrays));
  const std::vector<ClipView> lib = views(library);
  const SearchLibrary with_summaries(lib, summaries);
  for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
    SearchOptions options;
    options.k = 4;
    options.by = cost;
    const SearchResult with = search_library(library[5].view(), with_summaries, options);
    const SearchResult without = search_library(library[5].view(), lib, options);
    ASSERT_EQ(with.matches.size(), without.matches.size());
    for (std::size_t r = 0; r < with.matches.size(); ++r) {
      EXPECT_EQ(with.matches[r].clip, without.matches[r].clip);
      EXPECT_EQ(with.matches[r].distance, without.matches[r].distance);
    }
  }
}

// ---------------------------------------------------------------------------
// Clip mode: the distance is compare's, and the top k is the brute force's.

TEST(ClipSearch, DistanceIsWhatCompareComputes) {
  const testing::SynthLibrary lib = testing::synth_library(3, 2, 50);
  const Motion& query = lib.takes[0].motion;
  for (std::size_t c = 1; c < lib.takes.size(); ++c) {
    const Motion& clip = lib.takes[c].motion;
    const JointPairing pairing = pair_joints(clip.skeleton(), query.skeleton(), {});
    for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
      for (std::optional<double> band : {std::optional<double>{}, std::optional<double>{0.2}}) {
        // compare --warp dtw (align --cost / --band for the variants).
        DtwOptions dtw;
        dtw.cost = cost;
        dtw.band = band;
        const Motion aligned =
            apply_time_warp(clip, dynamic_time_warp(clip, query, pairing, dtw), query.fps());
        PairScorer scorer(aligned, query, pairing);
        const double expected =
            scorer
                .score(Metric::distance(cost == DtwCost::kAngular ? DistanceKind::kAngular
                                                                  : DistanceKind::kPosition))
                .score;
        EXPECT_EQ(clip_distance(lib.features[c].view(), lib.features[0].view(), cost, band),
                  expected)
            << c;
      }
    }
  }
}

// The brute force in the test's own words: every clip's distance, sorted.
std::vector<std::pair<double, int>> reference_ranking(const std::vector<ClipView>& lib,
                                                      const ClipView& query, DtwCost cost,
                                                      std::optional<double> band,
                                                      const std::vector<int>& exclude = {}) {
  std::vector<std::pair<double, int>> out;
  for (int c = 0; c < static_cast<int>(lib.size()); ++c) {
    if (std::find(exclude.begin(), exclude.end(), c) != exclude.end()) continue;
    try {
      out.push_back({clip_distance(lib[c], query, cost, band), c});
    } catch (const Error&) {
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ClipSearch, TopKIsTheBruteForcesForEveryKBandCostAndThreadCount) {
  std::mt19937_64 rng(17);
  std::vector<ClipFeatures> library;
  std::uniform_int_distribution<int> length(20, 60);
  for (int c = 0; c < 60; ++c)
    library.push_back(random_clip(rng, length(rng), 4, "c" + std::to_string(c)));
  // Near-duplicates of one clip, and one exact duplicate (a tie: index order).
  for (int d = 0; d < 5; ++d) {
    ClipFeatures copy = library[7];
    copy.name = "dup" + std::to_string(d);
    std::normal_distribution<double> noise(0.0, d == 0 ? 0.0 : 0.002 * d);
    for (double& v : copy.rotations) v += noise(rng);
    for (double& v : copy.positions) v += noise(rng);
    library.push_back(copy);
  }
  const std::vector<ClipView> lib = views(library);
  const ClipFeatures query_clip = library[7];
  const ClipView query = query_clip.view();
  int checked = 0;
  for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
    for (std::optional<double> band :
         {std::optional<double>{}, std::optional<double>{0.1}, std::optional<double>{0.3}}) {
      const auto expected = reference_ranking(lib, query, cost, band);
      for (int k : {1, 3, 10, 100}) {
        SearchOptions options;
        options.k = k;
        options.by = cost;
        options.band = band;
        options.prune = false;
        options.threads = 1;
        const SearchResult brute = search_library(query, lib, options);
        for (int threads : {1, 2, 3}) {
          options.prune = true;
          options.threads = threads;
          const SearchResult pruned = search_library(query, lib, options);
          ASSERT_EQ(pruned.matches.size(), std::min<std::size_t>(k, expected.size()));
          ASSERT_EQ(brute.matches.size(), pruned.matches.size());
          for (std::size_t r = 0; r < pruned.matches.size(); ++r) {
            EXPECT_EQ(pruned.matches[r].clip, expected[r].second) << "rank " << r << " k " << k;
            EXPECT_EQ(pruned.matches[r].distance, expected[r].first);
            EXPECT_EQ(brute.matches[r].clip, expected[r].second);
            EXPECT_EQ(brute.matches[r].distance, expected[r].first);
            EXPECT_EQ(pruned.matches[r].start_frame, 0);
            EXPECT_EQ(pruned.matches[r].end_frame, lib[pruned.matches[r].clip].frame_count - 1);
          }
          // Every candidate is accounted for: pruned by one bound, or computed.
          std::int64_t total = pruned.stats.dtw_computed;
          for (const PrunedCount& p : pruned.stats.pruned) total += p.count;
          EXPECT_EQ(total, pruned.stats.candidates);
          EXPECT_EQ(pruned.stats.candidates + pruned.stats.skipped,
                    static_cast<std::int64_t>(lib.size()));
          ++checked;
        }
        EXPECT_EQ(brute.stats.dtw_computed, brute.stats.candidates);
      }
    }
  }
  EXPECT_EQ(checked, 2 * 3 * 4 * 3);
}

TEST(ClipSearch, PrunesMostOfALibraryOfSyntheticTakes) {
  const testing::SynthLibrary lib = testing::synth_library(8, 6, 120);
  const std::vector<ClipView> library = views(lib.features);
  SearchOptions options;
  options.k = 3;
  options.band = 0.1;
  options.exclude = {0};
  const SearchResult result = search_library(library[0], library, options);
  const auto expected = reference_ranking(library, library[0], DtwCost::kAngular, 0.1, {0});
  ASSERT_EQ(result.matches.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(result.matches[r].clip, expected[r].second);
    EXPECT_EQ(result.matches[r].distance, expected[r].first);
    EXPECT_NE(result.matches[r].clip, 0);
  }
  EXPECT_EQ(result.stats.candidates, 47);
  EXPECT_LT(result.stats.dtw_computed, 20);
  // The other takes of the query's movement come first.
  EXPECT_LT(result.matches[0].clip, 6);
}

TEST(ClipSearch, ExcludedClipsAndSkippedLengths) {
  std::mt19937_64 rng(2);
  std::vector<ClipFeatures> library;
  library.push_back(random_clip(rng, 40, 2, "a"));
  library.push_back(random_clip(rng, 3, 2, "short"));  // no 0.05 band connects 3 to 40 frames
  library.push_back(random_clip(rng, 44, 2, "b"));
  const std::vector<ClipView> lib = views(library);
  SearchOptions options;
  options.band = 0.05;
  options.exclude = {0};
  const SearchResult result = search_library(lib[0], lib, options);
  ASSERT_EQ(result.matches.size(), 1u);
  EXPECT_EQ(result.matches[0].clip, 2);
  EXPECT_EQ(result.stats.skipped, 1);
  EXPECT_EQ(result.stats.candidates, 1);
}

// ---------------------------------------------------------------------------
// Two-stage ranking.

TEST(Rerank, TheClipsAreReadInPlaceThroughTheAlignment) {
  const testing::SynthLibrary lib = testing::synth_library(2, 1, 40);
  const ClipView clip = lib.features[1].view();
  const int joints = clip.joint_count;
  std::vector<int> alignment;
  for (int t = 0; t < 55; ++t) alignment.push_back(t * (clip.frame_count - 1) / 54);
  const PoseTrack track = aligned_clip_track(clip, alignment, 30.0);
  ASSERT_EQ(track.frame_count(), 55);
  ASSERT_EQ(track.joint_count(), joints);
  EXPECT_EQ(track.motion(), nullptr);
  for (int t = 0; t < 55; ++t) {
    for (int i = 0; i < joints; ++i) {
      const std::size_t sample = static_cast<std::size_t>(alignment[t]) * joints + i;
      const Eigen::Quaterniond q = track.rotation(t, i);
      EXPECT_EQ(q.w(), clip.rotations[sample * 4 + 0]);
      EXPECT_EQ(q.x(), clip.rotations[sample * 4 + 1]);
      EXPECT_EQ(q.y(), clip.rotations[sample * 4 + 2]);
      EXPECT_EQ(q.z(), clip.rotations[sample * 4 + 3]);
      EXPECT_EQ(track.euler_deg(t, i).x(), clip.euler_deg[sample * 3]);
    }
  }
  const PoseTrack whole = clip_track(clip);
  EXPECT_EQ(whole.frame_count(), clip.frame_count);
  EXPECT_EQ(whole.rotation(clip.frame_count - 1, joints - 1).z(), clip.rotations.back());
  alignment.back() = clip.frame_count;
  try {
    aligned_clip_track(clip, alignment, 30.0);
    ADD_FAILURE() << "an alignment past the clip's last frame was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_STREQ(e.what(), "alignment refers to a frame the clip does not have");
  }
}

TEST(Rerank, ScoreIsWhatCompareComputesAndOrdersTheShortlist) {
  const testing::SynthLibrary lib = testing::synth_library(4, 3, 60);
  const std::vector<ClipView> library = views(lib.features);
  const Motion& query = lib.takes[0].motion;
  const Metric metrics[] = {*Metric::parse("kendall-displacement"), *Metric::parse("pearson-euler"),
                            *Metric::parse("spearman-quaternion"), *Metric::parse("pearson-logmap"),
                            *Metric::parse("kendall-matrix")};
  for (const Metric& metric : metrics) {
    for (int c : {1, 4, 9}) {
      const Motion& clip = lib.takes[c].motion;
      const JointPairing pairing = pair_joints(clip.skeleton(), query.skeleton(), {});
      const Motion aligned =
          apply_time_warp(clip, dynamic_time_warp(clip, query, pairing), query.fps());
      PairScorer scorer(aligned, query, pairing);
      EXPECT_EQ(rerank_score(library[c], library[0], metric, DtwCost::kAngular),
                scorer.score(metric).score)
          << metric.name() << " clip " << c;
    }
  }
  SearchOptions options;
  options.k = 4;
  options.rerank = metrics[0];
  options.shortlist = 8;
  options.exclude = {0};
  const SearchResult result = search_library(library[0], library, options);
  ASSERT_EQ(result.matches.size(), 4u);
  // The shortlist is the distance stage's top 8; the results its best 4 by score.
  SearchOptions distance_only = options;
  distance_only.rerank.reset();
  distance_only.k = 8;
  const SearchResult shortlist = search_library(library[0], library, distance_only);
  std::vector<std::pair<double, int>> by_score;
  for (const SearchMatch& m : shortlist.matches) {
    by_score.push_back(
        {-rerank_score(library[m.clip], library[0], metrics[0], DtwCost::kAngular), m.clip});
  }
  std::stable_sort(by_score.begin(), by_score.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(result.matches[r].clip, by_score[r].second);
    EXPECT_EQ(*result.matches[r].score, -by_score[r].first);
    const auto it =
        std::find_if(shortlist.matches.begin(), shortlist.matches.end(),
                     [&](const SearchMatch& m) { return m.clip == result.matches[r].clip; });
    EXPECT_EQ(result.matches[r].distance, it->distance);
  }
}

// ---------------------------------------------------------------------------
// Subsequence mode.

struct RefMatch {
  int clip, start, end;
  double distance;
};

// Brute force in the test's own words: every segment [a, b] of every clip
// through dtw_from_cost_matrix, the best a per b, then the greedy choice.
std::vector<RefMatch> reference_subsequences(const std::vector<ClipView>& lib,
                                             const ClipView& query, DtwCost cost, int k) {
  const detail::DtwTargetColumns columns(
      cost == DtwCost::kAngular ? query.rotations : query.positions, query.frame_count,
      query.joint_count, cost);
  const int n = query.frame_count;
  std::vector<RefMatch> candidates;
  for (int c = 0; c < static_cast<int>(lib.size()); ++c) {
    const std::vector<double> prepared = detail::prepared_values(lib[c], cost);
    const int m = lib[c].frame_count;
    Eigen::MatrixXd full(m, n);
    std::vector<double> row(n);
    for (int i = 0; i < m; ++i) {
      columns.fill_row(prepared.data() + static_cast<std::size_t>(i) * columns.input_width(), 0,
                       n - 1, row.data());
      for (int j = 0; j < n; ++j) full(i, j) = row[j];
    }
    for (int b = 0; b < m; ++b) {
      double best = kInf;
      int best_a = 0;
      for (int a = 0; a <= b; ++a) {
        const double total = dtw_from_cost_matrix(full.block(a, 0, b - a + 1, n)).total_cost;
        if (total < best) {
          best = total;
          best_a = a;
        }
      }
      candidates.push_back({c, best_a, b, best / (static_cast<double>(n) * query.joint_count)});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const RefMatch& x, const RefMatch& y) { return x.distance < y.distance; });
  std::vector<RefMatch> kept;
  for (const RefMatch& m : candidates) {
    bool fits = true;
    for (const RefMatch& o : kept) {
      if (o.clip == m.clip && std::min(o.end, m.end) - std::max(o.start, m.start) + 1 > n / 2)
        fits = false;
    }
    if (fits) kept.push_back(m);
    if (static_cast<int>(kept.size()) == k) break;
  }
  return kept;
}

TEST(SubsequenceSearch, MatchesTheBruteForceOverEverySegment) {
  std::mt19937_64 rng(23);
  int compared = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int joints = 1 + trial % 3;
    std::vector<ClipFeatures> library;
    for (int c = 0; c < 3; ++c)
      library.push_back(random_clip(rng, 25 + 7 * c, joints, "r" + std::to_string(c)));
    // Plant the query (perturbed, and time-stretched by repeating frames) in clip 1.
    ClipFeatures query = random_clip(rng, 9 + trial, joints, "q");
    for (int f = 0; f < query.frame_count; ++f) {
      for (int v = 0; v < joints * 4; ++v) {
        library[1].rotations[(static_cast<std::size_t>(5 + f + f / 3) * joints) * 4 + v] =
            query.rotations[static_cast<std::size_t>(f) * joints * 4 + v] * (1 + 1e-4 * v);
      }
    }
    const std::vector<ClipView> lib = views(library);
    for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
      for (int k : {1, 4, 9}) {
        const std::vector<RefMatch> expected = reference_subsequences(lib, query.view(), cost, k);
        SearchOptions options;
        options.mode = SearchMode::kSubsequence;
        options.k = k;
        options.by = cost;
        for (bool prune : {false, true}) {
          for (int threads : {1, 2}) {
            options.prune = prune;
            options.threads = threads;
            const SearchResult result = search_library(query.view(), lib, options);
            ASSERT_EQ(result.matches.size(), expected.size());
            for (std::size_t r = 0; r < expected.size(); ++r) {
              EXPECT_EQ(result.matches[r].clip, expected[r].clip) << trial << " rank " << r;
              EXPECT_EQ(result.matches[r].start_frame, expected[r].start) << trial << " rank " << r;
              EXPECT_EQ(result.matches[r].end_frame, expected[r].end) << trial << " rank " << r;
              EXPECT_NEAR(result.matches[r].distance, expected[r].distance,
                          1e-12 * (1 + expected[r].distance));
            }
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 6 * 2 * 3 * 4);
}

TEST(SubsequenceSearch, PrunedEqualsBruteForceOnALibraryOfTakes) {
  const testing::SynthLibrary lib = testing::synth_library(6, 3, 150);
  const std::vector<ClipView> library = views(lib.features);
  // The query: the middle of take 4.
  ClipFeatures query = lib.features[4];
  const int first = 40;
  const int frames = 50;
  auto cut = [&](std::vector<double>& values, int width) {
    const std::size_t per = static_cast<std::size_t>(query.joint_count()) * width;
    values =
        std::vector<double>(values.begin() + per * first, values.begin() + per * (first + frames));
  };
  cut(query.rotations, 4);
  cut(query.euler_deg, 3);
  cut(query.positions, 3);
  query.frame_count = frames;
  for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
    SearchOptions options;
    options.mode = SearchMode::kSubsequence;
    options.k = 5;
    options.by = cost;
    options.prune = false;
    const SearchResult brute = search_library(query.view(), library, options);
    options.prune = true;
    for (int threads : {1, 2}) {
      options.threads = threads;
      const SearchResult pruned = search_library(query.view(), library, options);
      ASSERT_EQ(pruned.matches.size(), 5u);
      for (int r = 0; r < 5; ++r) {
        EXPECT_EQ(pruned.matches[r].clip, brute.matches[r].clip);
        EXPECT_EQ(pruned.matches[r].start_frame, brute.matches[r].start_frame);
        EXPECT_EQ(pruned.matches[r].end_frame, brute.matches[r].end_frame);
        EXPECT_EQ(pruned.matches[r].distance, brute.matches[r].distance);
      }
      EXPECT_GT(pruned.stats.cells_pruned + pruned.stats.pruned[0].count, 0);
    }
    // It finds where the query came from.
    EXPECT_EQ(brute.matches[0].clip, 4);
    EXPECT_NEAR(brute.matches[0].start_frame, first, 1);
    EXPECT_NEAR(brute.matches[0].end_frame, first + frames - 1, 1);
    EXPECT_LT(brute.matches[0].distance, 1e-6);
    // Kept matches overlap by at most half the query.
    for (std::size_t a = 0; a < brute.matches.size(); ++a) {
      for (std::size_t b = 0; b < a; ++b) {
        if (brute.matches[a].clip != brute.matches[b].clip) continue;
        const int overlap = std::min(brute.matches[a].end_frame, brute.matches[b].end_frame) -
                            std::max(brute.matches[a].start_frame, brute.matches[b].start_frame) +
                            1;
        EXPECT_LE(overlap, frames / 2);
      }
    }
  }
}

TEST(SubsequenceSearch, LongRecordingWithASpeculativeThresholdEqualsBruteForce) {
  // Long enough for the engine to compute a prefix exactly and use its
  // matches as a threshold for the rest (checked afterwards).
  std::mt19937_64 rng(31);
  ClipFeatures recording = random_clip(rng, 9000, 2, "recording", 0.05);
  const ClipFeatures query = random_clip(rng, 24, 2, "q", 0.05);
  // The query planted (perturbed) early and late in the recording.
  for (int at : {300, 5000, 5100, 8500}) {
    for (int f = 0; f < 24; ++f) {
      for (int v = 0; v < 8; ++v) {
        recording.rotations[static_cast<std::size_t>(at + f) * 8 + v] =
            query.rotations[static_cast<std::size_t>(f) * 8 + v] * (1 + 1e-3 * (at % 7));
      }
      for (int v = 0; v < 6; ++v) {
        recording.positions[static_cast<std::size_t>(at + f) * 6 + v] =
            query.positions[static_cast<std::size_t>(f) * 6 + v];
      }
    }
  }
  const ClipFeatures other = random_clip(rng, 500, 2, "other", 0.05);
  const std::vector<ClipFeatures> clips = {other, recording};
  const std::vector<ClipView> library = views(clips);
  for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
    for (int k : {1, 3, 12}) {
      SearchOptions options;
      options.mode = SearchMode::kSubsequence;
      options.k = k;
      options.by = cost;
      options.prune = false;
      const SearchResult brute = search_library(query.view(), library, options);
      options.prune = true;
      for (int threads : {1, 2}) {
        options.threads = threads;
        const SearchResult pruned = search_library(query.view(), library, options);
        ASSERT_EQ(pruned.matches.size(), brute.matches.size());
        for (std::size_t r = 0; r < brute.matches.size(); ++r) {
          EXPECT_EQ(pruned.matches[r].clip, brute.matches[r].clip) << k << " " << r;
          EXPECT_EQ(pruned.matches[r].start_frame, brute.matches[r].start_frame) << k << " " << r;
          EXPECT_EQ(pruned.matches[r].end_frame, brute.matches[r].end_frame) << k << " " << r;
          EXPECT_EQ(pruned.matches[r].distance, brute.matches[r].distance) << k << " " << r;
        }
        EXPECT_GT(pruned.stats.cells_pruned, 0);
      }
      if (k >= 3) {
        // The planted copies are found.
        for (int r = 0; r < 3; ++r) {
          const int start = brute.matches[r].start_frame;
          const bool planted = std::abs(start - 300) <= 2 || std::abs(start - 5000) <= 2 ||
                               std::abs(start - 5100) <= 2 || std::abs(start - 8500) <= 2;
          EXPECT_TRUE(planted) << start;
          EXPECT_EQ(brute.matches[r].clip, 1);
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Refusals.

TEST(SearchRefusals, BadOptionsAndInputs) {
  std::mt19937_64 rng(1);
  std::vector<ClipFeatures> library = {random_clip(rng, 30, 2, "a"), random_clip(rng, 30, 2, "b")};
  const std::vector<ClipView> lib = views(library);
  const ClipView query = library[0].view();
  auto code_of = [&](const SearchOptions& options, const ClipView& q) {
    try {
      search_library(q, lib, options);
    } catch (const Error& error) {
      return exit_code(error.kind());
    }
    return 0;
  };
  SearchOptions bad_k;
  bad_k.k = 0;
  EXPECT_EQ(code_of(bad_k, query), 1);
  SearchOptions bad_band;
  bad_band.band = 0.0;
  EXPECT_EQ(code_of(bad_band, query), 1);
  bad_band.band = std::nan("");
  EXPECT_EQ(code_of(bad_band, query), 1);
  SearchOptions distance_rerank;
  distance_rerank.rerank = Metric::distance(DistanceKind::kAngular);
  EXPECT_EQ(code_of(distance_rerank, query), 1);
  SearchOptions subsequence_band;
  subsequence_band.mode = SearchMode::kSubsequence;
  subsequence_band.band = 0.1;
  EXPECT_EQ(code_of(subsequence_band, query), 1);
  SearchOptions long_query;
  long_query.mode = SearchMode::kSubsequence;
  const ClipFeatures longer = random_clip(rng, 31, 2, "long");
  EXPECT_EQ(code_of(long_query, longer.view()), 3);
  const ClipFeatures other_joints = random_clip(rng, 30, 3, "three");
  EXPECT_EQ(code_of(SearchOptions{}, other_joints.view()), 3);
  ClipFeatures no_euler = library[1];
  no_euler.euler_deg.clear();
  SearchOptions euler_rerank;
  euler_rerank.rerank = *Metric::parse("pearson-euler");
  EXPECT_EQ(code_of(euler_rerank, no_euler.view()), 3);
}

}  // namespace
}  // namespace motionsim
