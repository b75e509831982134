// The DTW cost tables: skewed strips and single cells agree bit for bit,
// every instruction-set build agrees with eq. 1 computed independently, the
// AVX2 and AVX-512 builds agree bit for bit, and DTW on motions is the
// definition run on the table's own matrix.

#include "warp/dtw_cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "warp/dtw_band.h"
#include "warp/dtw_guide.h"
#include "warp/dtw_kernel.h"
#include "warp_test_motions.h"

namespace motionsim::detail {
namespace {

using motionsim::testing::make_wavy_motion;
using motionsim::testing::pair_all;

constexpr DtwIsa kAllIsas[] = {DtwIsa::kBaseline, DtwIsa::kAvx2, DtwIsa::kAvx512};

const char* isa_name(DtwIsa isa) {
  return isa == DtwIsa::kAvx512 ? "avx512" : isa == DtwIsa::kAvx2 ? "avx2" : "baseline";
}

// The whole matrix through fill_cells, one call for all cells.
Eigen::MatrixXd matrix_of_cells(const DtwCostTable& table) {
  std::vector<int> rows;
  std::vector<int> cols;
  for (int i = 0; i < table.input_frames(); ++i) {
    for (int j = 0; j < table.target_frames(); ++j) {
      rows.push_back(i);
      cols.push_back(j);
    }
  }
  std::vector<double> out(rows.size());
  table.fill_cells(rows.data(), cols.data(), static_cast<int>(rows.size()), out.data());
  Eigen::MatrixXd c(table.input_frames(), table.target_frames());
  for (std::size_t k = 0; k < rows.size(); ++k) c(rows[k], cols[k]) = out[k];
  return c;
}

// The whole matrix through fill_row.
Eigen::MatrixXd matrix_of(const DtwCostTable& table) {
  Eigen::MatrixXd c(table.input_frames(), table.target_frames());
  std::vector<double> row(static_cast<std::size_t>(c.cols()));
  for (int i = 0; i < c.rows(); ++i) {
    table.fill_row(i, 0, static_cast<int>(c.cols()) - 1, row.data());
    for (int j = 0; j < c.cols(); ++j) c(i, j) = row[j];
  }
  return c;
}

// The same cells through fill_strip, strip by strip and step by step.
Eigen::MatrixXd matrix_of_strips(const DtwCostTable& table) {
  const int m = table.input_frames();
  const int n = table.target_frames();
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(m, n, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> out(kDtwLanes * kDtwStripChunk);
  for (int row0 = 0; row0 < m; row0 += kDtwLanes) {
    for (int t0 = 0; t0 < n + kDtwLanes - 1; t0 += kDtwStripChunk) {
      table.fill_strip(row0, t0, kDtwStripChunk, out.data());
      for (int s = 0; s < kDtwStripChunk; ++s) {
        for (int r = 0; r < kDtwLanes; ++r) {
          const int i = row0 + r;
          const int j = t0 + s - r;
          if (i < m && j >= 0 && j < n) c(i, j) = out[kDtwLanes * s + r];
        }
      }
    }
  }
  return c;
}

// Eq. 1 summed over the joints with std::acos on Eigen's dot product: an
// independent evaluation (no shared code with the tables).
Eigen::MatrixXd angular_by_definition(const Motion& a, const Motion& b, const JointPairing& p) {
  Eigen::MatrixXd c(a.frame_count(), b.frame_count());
  for (int i = 0; i < c.rows(); ++i) {
    for (int j = 0; j < c.cols(); ++j) {
      double sum = 0.0;
      for (int k = 0; k < p.size(); ++k) {
        const double dot =
            a.rotation(i, p.a[k]).normalized().dot(b.rotation(j, p.b[k]).normalized());
        sum += std::acos(std::min(1.0, std::abs(dot)));
      }
      c(i, j) = 2.0 / std::numbers::pi * sum;
    }
  }
  return c;
}

// Two clips that share some poses exactly (|q_a . q_b| = 1 up to rounding,
// where acos is most sensitive) and differ elsewhere.
struct ClipPair {
  Motion a;
  Motion b;
  JointPairing joints;
};
ClipPair clip_pair(int m, int n) {
  Motion a = make_wavy_motion(m, 9);
  Motion b = make_wavy_motion(n, 9);
  for (int f = 0; f < std::min(m, n); f += 5) {
    for (int j = 0; j < 9; ++j) b.rotation(f, j) = a.rotation(f, j);
  }
  JointPairing p = pair_all(a.skeleton());
  return {std::move(a), std::move(b), std::move(p)};
}

TEST(DtwCostTable, StripsRowsAndCellsGiveTheSameBits) {
  // The kernel's pruning bound is summed from fill_cells while the
  // recursion reads fill_strip: they must be the same numbers (and
  // fill_row, which other modules use, too).
  const ClipPair clips = clip_pair(29, 45);
  for (DtwIsa isa : kAllIsas) {
    if (!dtw_isa_available(isa)) continue;
    for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
      SCOPED_TRACE(std::string(isa_name(isa)) + " " + std::string(dtw_cost_name(cost)));
      const DtwCostTable table(clips.a, clips.b, clips.joints, cost, isa);
      const Eigen::MatrixXd rows = matrix_of(table);
      const Eigen::MatrixXd cells = matrix_of_cells(table);
      const Eigen::MatrixXd strips = matrix_of_strips(table);
      for (Eigen::Index k = 0; k < cells.size(); ++k) {
        ASSERT_EQ(cells.data()[k], strips.data()[k]) << k;
        ASSERT_EQ(rows.data()[k], strips.data()[k]) << k;
      }
      // A row from the middle.
      std::vector<double> part(7);
      table.fill_row(3, 20, 26, part.data());
      for (int j = 0; j < 7; ++j) EXPECT_EQ(part[j], cells(3, 20 + j));
    }
  }
}

TEST(DtwCostTable, AngularCostIsEquationOneOnEveryBuild) {
  // Up to rounding of the dot product, which acos turns into up to ~1e-8
  // where rotations nearly coincide (d acos / dx is unbounded at x = 1).
  const ClipPair clips = clip_pair(23, 31);
  const Eigen::MatrixXd expected = angular_by_definition(clips.a, clips.b, clips.joints);
  for (DtwIsa isa : kAllIsas) {
    if (!dtw_isa_available(isa)) continue;
    SCOPED_TRACE(isa_name(isa));
    const Eigen::MatrixXd c =
        matrix_of(DtwCostTable(clips.a, clips.b, clips.joints, DtwCost::kAngular, isa));
    EXPECT_LT((c - expected).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(DtwCostTable, AcosOfExactDotsIsWithinOneUlpOfTheLibrary) {
  // q_a = identity and q_b = (cos, sin, 0, 0)-style rotations whose dot
  // with it is the chosen x exactly (1 * x + 0 + 0 + 0), so the kernel's
  // acos is checked without the dot product's rounding: oracle std::acos.
  auto skeleton = testing::make_star_skeleton(2);
  const int count = 4001;
  Motion a(skeleton, 30.0, 1, false);
  Motion b(skeleton, 30.0, count, false);
  a.rotation(0, 1) = Eigen::Quaterniond::Identity();
  std::vector<double> x(count);
  for (int f = 0; f < count; ++f) {
    x[f] = f / (count - 1.0);
    // Eigen stores (x, y, z, w); the identity's only non-zero component is w.
    b.rotation(f, 1) = Eigen::Quaterniond(x[f], std::sqrt(1.0 - x[f] * x[f]), 0.0, 0.0);
  }
  JointPairing p;
  p.names = {"Joint1"};
  p.a = {1};
  p.b = {1};
  for (DtwIsa isa : kAllIsas) {
    if (!dtw_isa_available(isa)) continue;
    SCOPED_TRACE(isa_name(isa));
    const DtwCostTable table(a, b, p, DtwCost::kAngular, isa);
    std::vector<double> c(count);
    table.fill_row(0, 0, count - 1, c.data());
    double worst = 0.0;
    for (int f = 0; f < count; ++f) {
      // Normalizing b may move x by an ulp; compare against its own dot.
      const double dot = b.rotation(f, 1).normalized().w();
      worst =
          std::max(worst, std::abs(c[f] - 2.0 / std::numbers::pi * std::acos(std::min(1.0, dot))));
    }
    EXPECT_LT(worst, 1e-15);
  }
}

TEST(DtwCostTable, Avx2AndAvx512GiveIdenticalCosts) {
  if (!dtw_isa_available(DtwIsa::kAvx2) || !dtw_isa_available(DtwIsa::kAvx512)) {
    GTEST_SKIP() << "this CPU lacks AVX2 or AVX-512";
  }
  const ClipPair clips = clip_pair(40, 33);
  for (DtwCost cost : {DtwCost::kAngular, DtwCost::kPosition}) {
    const Eigen::MatrixXd avx2 =
        matrix_of(DtwCostTable(clips.a, clips.b, clips.joints, cost, DtwIsa::kAvx2));
    const Eigen::MatrixXd avx512 =
        matrix_of(DtwCostTable(clips.a, clips.b, clips.joints, cost, DtwIsa::kAvx512));
    for (Eigen::Index k = 0; k < avx2.size(); ++k) ASSERT_EQ(avx2.data()[k], avx512.data()[k]) << k;
  }
}

TEST(DtwCostTable, PositionCostIsTheDistanceOfRootRelativePositions) {
  const ClipPair clips = clip_pair(17, 26);
  std::vector<Eigen::Vector3d> pa(static_cast<std::size_t>(17) * 9);
  std::vector<Eigen::Vector3d> pb(static_cast<std::size_t>(26) * 9);
  compute_root_relative_positions(clips.a, 0, clips.joints.a, pa);
  compute_root_relative_positions(clips.b, 0, clips.joints.b, pb);
  for (DtwIsa isa : kAllIsas) {
    if (!dtw_isa_available(isa)) continue;
    const Eigen::MatrixXd c =
        matrix_of(DtwCostTable(clips.a, clips.b, clips.joints, DtwCost::kPosition, isa));
    for (int i = 0; i < 17; ++i) {
      for (int j = 0; j < 26; ++j) {
        double sum = 0.0;
        for (int k = 0; k < 9; ++k) sum += (pa[i * 9 + k] - pb[j * 9 + k]).norm();
        EXPECT_NEAR(c(i, j), sum, 1e-12 * (1.0 + sum)) << isa_name(isa);
      }
    }
  }
}

TEST(DtwCostTable, DtwOfMotionsIsTheDefinitionOnTheTablesMatrix) {
  // run_dtw on the table (skewed strips, pruning) against run_dtw on the
  // table's matrix without pruning, for lengths that are not multiples of
  // the strip height, with and without a band, and every build.
  for (const auto& [m, n] : {std::pair{61, 61}, std::pair{50, 77}, std::pair{93, 40}}) {
    const ClipPair clips = clip_pair(m, n);
    for (DtwIsa isa : kAllIsas) {
      if (!dtw_isa_available(isa)) continue;
      for (std::optional<double> fraction : {std::optional<double>{}, std::optional<double>{0.2}}) {
        SCOPED_TRACE(::testing::Message()
                     << m << " x " << n << " " << isa_name(isa) << (fraction ? " band" : ""));
        const DtwCostTable table(clips.a, clips.b, clips.joints, DtwCost::kAngular, isa);
        const DtwBand band = make_dtw_band(m, n, fraction, DtwOptions{}.max_cells);
        DtwRunStats stats;
        const DtwResult r = run_dtw(band, table, true, &stats);
        EXPECT_TRUE(stats.pruned);
        EXPECT_FALSE(stats.rerun);
        DtwOptions options;
        options.band = fraction;
        const DtwResult expected = dtw_from_cost_matrix(matrix_of(table), options);
        EXPECT_EQ(r.total_cost, expected.total_cost);
        EXPECT_EQ(r.path, expected.path);
        const DtwResult unpruned = run_dtw(band, table, false);
        EXPECT_EQ(unpruned.total_cost, expected.total_cost);
        EXPECT_EQ(unpruned.path, expected.path);
        // With the coarse guide path's bound, as dynamic_time_warp runs it.
        const std::vector<std::pair<int, int>> guide =
            dtw_guide_path(clips.a, clips.b, clips.joints, options, band);
        DtwRunStats guided_stats;
        const DtwResult guided = run_dtw(band, table, true, &guided_stats, guide);
        EXPECT_EQ(guided.total_cost, expected.total_cost);
        EXPECT_EQ(guided.path, expected.path);
        EXPECT_FALSE(guided_stats.rerun);
        EXPECT_LE(guided_stats.cells_computed, stats.cells_computed * 11 / 10);
      }
    }
  }
}

TEST(DtwGuide, ACoarsePathPrunesMoreThanTheDiagonal) {
  // The target is the input played with a bend in time (slow, then fast),
  // so the best path leaves the diagonal and the diagonal's cost is a loose
  // bound; the coarse DTW's path is nearly the best one.
  const Motion a = make_wavy_motion(400, 9);
  Motion b = make_wavy_motion(450, 9);
  for (int f = 0; f < 450; ++f) {
    const double s = f / 449.0;
    const double u = s * s * (3.0 - 2.0 * s);  // smoothstep: slow at both ends
    for (int j = 0; j < 9; ++j) b.rotation(f, j) = testing::wavy_rotation(j, u);
  }
  const JointPairing p = pair_all(a.skeleton());
  const DtwCostTable table(a, b, p, DtwCost::kAngular);
  for (std::optional<double> fraction : {std::optional<double>{}, std::optional<double>{0.4}}) {
    DtwOptions options;
    options.band = fraction;
    const DtwBand band = make_dtw_band(400, 450, fraction, options.max_cells);
    const std::vector<std::pair<int, int>> guide = dtw_guide_path(a, b, p, options, band);
    ASSERT_FALSE(guide.empty());
    for (const auto& [i, j] : guide) ASSERT_TRUE(j >= band.lo[i] && j <= band.hi[i]);
    EXPECT_EQ(guide.front(), (std::pair{0, 0}));
    EXPECT_EQ(guide.back(), (std::pair{399, 449}));
    DtwRunStats diagonal_only;
    DtwRunStats guided;
    const DtwResult r1 = run_dtw(band, table, true, &diagonal_only);
    const DtwResult r2 = run_dtw(band, table, true, &guided, guide);
    EXPECT_EQ(r1.path, r2.path);
    EXPECT_EQ(r1.total_cost, r2.total_cost);
    EXPECT_TRUE(guided.guided);
    EXPECT_LT(guided.cells_computed, diagonal_only.cells_computed * 9 / 10)
        << guided.cells_computed << " vs " << diagonal_only.cells_computed;
    // dynamic_time_warp gives the same.
    const DtwResult public_result = dynamic_time_warp(a, b, p, options);
    EXPECT_EQ(public_result.path, r1.path);
    EXPECT_EQ(public_result.total_cost, r1.total_cost);
  }
  // A path that is not a complete one is ignored.
  const DtwBand full = make_dtw_band(400, 450, std::nullopt, DtwOptions{}.max_cells);
  const std::vector<std::pair<int, int>> broken = {{0, 0}, {2, 2}, {399, 449}};
  DtwRunStats stats;
  const DtwResult r = run_dtw(full, table, true, &stats, broken);
  EXPECT_FALSE(stats.guided);
  EXPECT_EQ(r.total_cost, run_dtw(full, table, false).total_cost);
  // Narrow bands get no guide (nothing to prune inside them), short clips neither.
  DtwOptions narrow;
  narrow.band = 0.1;
  EXPECT_TRUE(
      dtw_guide_path(a, b, p, narrow, make_dtw_band(400, 450, 0.1, narrow.max_cells)).empty());
  EXPECT_TRUE(dtw_guide_path(make_wavy_motion(40, 9), make_wavy_motion(50, 9), p, DtwOptions{},
                             make_dtw_band(40, 50, std::nullopt, DtwOptions{}.max_cells))
                  .empty());
}

TEST(DtwCostTable, RefusesNonFiniteInputNamingClipAndFrame) {
  const Motion a = make_wavy_motion(6, 3);
  Motion b = a.clone();
  b.rotation(4, 2) = Eigen::Quaterniond(std::nan(""), 0, 0, 0);
  const JointPairing p = pair_all(a.skeleton());
  try {
    DtwCostTable(a, b, p, DtwCost::kAngular);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kCorruptInput);
    EXPECT_NE(std::string(e.what()).find("'Joint2' is not finite in target frame 4"),
              std::string::npos)
        << e.what();
  }
  // (In the star rig no position depends on a rotation: the leaves' own
  // rotations move nothing below them, and the root's cancels out.)
  EXPECT_NO_THROW(DtwCostTable(a, b, p, DtwCost::kPosition));
  Motion c = a.clone();
  c.translation(1, 2) = Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0);
  try {
    DtwCostTable(c, a, p, DtwCost::kPosition);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("input frame 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motionsim::detail
