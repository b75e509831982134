// DTW on hand-computed cost matrices: the recursion, the tie rule, the band.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim {
namespace {

using Path = std::vector<std::pair<int, int>>;

Eigen::MatrixXd abs_difference(const std::vector<double>& x, const std::vector<double>& y) {
  Eigen::MatrixXd c(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < y.size(); ++j) c(i, j) = std::abs(x[i] - y[j]);
  }
  return c;
}

// Textbook symmetric DTW (dtw-python's `symmetric1` step pattern, all weights
// 1) over the full matrix, written independently as the plain definition.
double reference_dtw(const Eigen::MatrixXd& c) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd t = Eigen::MatrixXd::Constant(c.rows(), c.cols(), inf);
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    for (Eigen::Index j = 0; j < c.cols(); ++j) {
      if (i == 0 && j == 0) {
        t(0, 0) = c(0, 0);
        continue;
      }
      double best = inf;
      if (i > 0) best = std::min(best, t(i - 1, j));
      if (j > 0) best = std::min(best, t(i, j - 1));
      if (i > 0 && j > 0) best = std::min(best, t(i - 1, j - 1));
      t(i, j) = c(i, j) + best;
    }
  }
  return t(c.rows() - 1, c.cols() - 1);
}

// Checks the boundary and step conditions and returns the path's cost.
double checked_path_cost(const Path& path, const Eigen::MatrixXd& c) {
  EXPECT_EQ(path.front(), std::make_pair(0, 0));
  EXPECT_EQ(path.back(),
            std::make_pair(static_cast<int>(c.rows()) - 1, static_cast<int>(c.cols()) - 1));
  double sum = c(path[0].first, path[0].second);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int di = path[k].first - path[k - 1].first;
    const int dj = path[k].second - path[k - 1].second;
    EXPECT_TRUE((di == 1 || di == 0) && (dj == 1 || dj == 0) && di + dj > 0) << "bad step at " << k;
    sum += c(path[k].first, path[k].second);
  }
  return sum;
}

TEST(DtwKernel, TextbookPairHasZeroCost) {
  // x = [1, 2, 3], y = [1, 2, 2, 3]: y repeats 2, so the warp matching x[1]
  // to both 2s costs 0 (hand-computed, and dtw-python's symmetric1 gives 0).
  const Eigen::MatrixXd c = abs_difference({1, 2, 3}, {1, 2, 2, 3});
  const DtwResult r = dtw_from_cost_matrix(c);
  EXPECT_EQ(r.total_cost, 0.0);
  EXPECT_EQ(r.path, (Path{{0, 0}, {1, 1}, {1, 2}, {2, 3}}));
  EXPECT_EQ(r.input_frame_of_target, (std::vector<int>{0, 1, 1, 2}));
  EXPECT_EQ(r.stored_cells, 12);
  EXPECT_EQ(r.band_half_width, -1);
}

TEST(DtwKernel, HandComputedFourByFive) {
  // T by hand (eq. 6), rows:
  //   1  4  8 10 15
  //   3  2  4  7  8
  //   6  4  3  4  6
  //  10  8  5  6  5
  // Backtracking (eq. 7) from (3,4): diag -> (2,3), left -> (2,2),
  // diag -> (1,1), diag -> (0,0). Total T(3,4) = 5 = 1+1+1+1+1 on the path.
  Eigen::MatrixXd c(4, 5);
  c << 1, 3, 4, 2, 5,  //
      2, 1, 2, 3, 1,   //
      3, 2, 1, 1, 2,   //
      4, 4, 2, 3, 1;
  const DtwResult r = dtw_from_cost_matrix(c);
  EXPECT_EQ(r.total_cost, 5.0);
  EXPECT_EQ(r.path, (Path{{0, 0}, {1, 1}, {2, 2}, {2, 3}, {3, 4}}));
  EXPECT_EQ(r.input_frame_of_target, (std::vector<int>{0, 1, 2, 2, 3}));
}

TEST(DtwKernel, TiesPreferDiagonalThenUp) {
  // All-zero 2x2: the three predecessors of (1,1) tie at 0; the diagonal wins.
  EXPECT_EQ(dtw_from_cost_matrix(Eigen::MatrixXd::Zero(2, 2)).path, (Path{{0, 0}, {1, 1}}));
  // Symmetric 3x3 where T(1,2) = T(2,1) = 2 < T(1,1) = 9 (by hand: rows of T
  // are [0 1 6], [1 9 2], [6 2 2]); at (2,2) up and left tie, and (i-1, j)
  // wins: the path runs along the top, not down the left.
  Eigen::MatrixXd c(3, 3);
  c << 0, 1, 5,  //
      1, 9, 1,   //
      5, 1, 0;
  const DtwResult r = dtw_from_cost_matrix(c);
  EXPECT_EQ(r.total_cost, 2.0);
  EXPECT_EQ(r.path, (Path{{0, 0}, {0, 1}, {1, 2}, {2, 2}}));
  // First-match rule: target frame 2 is matched by input frames 1 and 2.
  EXPECT_EQ(r.input_frame_of_target, (std::vector<int>{0, 0, 1}));
}

TEST(DtwKernel, SingleRowAndColumn) {
  // Only one path exists; its cost is the sum of the row (column).
  Eigen::MatrixXd row(1, 3);
  row << 1, 2, 3;
  EXPECT_EQ(dtw_from_cost_matrix(row).total_cost, 6.0);
  EXPECT_EQ(dtw_from_cost_matrix(row.transpose()).path, (Path{{0, 0}, {1, 0}, {2, 0}}));
  DtwOptions banded;
  banded.band = 0.01;  // ignored: one row has only one path
  EXPECT_EQ(dtw_from_cost_matrix(row, banded).total_cost, 6.0);
}

TEST(DtwKernel, AgreesWithTheDefinitionOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  std::uniform_int_distribution<int> size(1, 40);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::MatrixXd c(size(rng), size(rng));
    for (Eigen::Index k = 0; k < c.size(); ++k) c.data()[k] = value(rng);
    const DtwResult r = dtw_from_cost_matrix(c);
    EXPECT_NEAR(r.total_cost, reference_dtw(c), 1e-12);
    EXPECT_NEAR(checked_path_cost(r.path, c), r.total_cost, 1e-12);
    EXPECT_LE(r.path.size(), static_cast<std::size_t>(c.rows() + c.cols() - 1));
  }
}

TEST(DtwKernel, NeverAboveLockStepOnEqualLengths) {
  // The diagonal is one admissible path, so the optimum cannot cost more.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd c(30, 30);
    for (Eigen::Index k = 0; k < c.size(); ++k) c.data()[k] = value(rng);
    EXPECT_LE(dtw_from_cost_matrix(c).total_cost, c.diagonal().sum() + 1e-12);
  }
}

// Cells (i, j) with |j - i (n-1)/(m-1)| <= w, counted cell by cell.
std::int64_t band_area(int m, int n, int w) {
  std::int64_t count = 0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      const std::int64_t lhs =
          std::abs(static_cast<std::int64_t>(j) * (m - 1) - static_cast<std::int64_t>(i) * (n - 1));
      if (lhs <= static_cast<std::int64_t>(w) * (m - 1)) ++count;
    }
  }
  return count;
}

TEST(DtwKernel, BandedStaysInTheBandAndStoresOnlyIt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  for (const auto& [m, n] : {std::pair{60, 60}, std::pair{50, 80}, std::pair{90, 40}}) {
    Eigen::MatrixXd c(m, n);
    for (Eigen::Index k = 0; k < c.size(); ++k) c.data()[k] = value(rng);
    DtwOptions options;
    options.band = 0.1;
    const DtwResult r = dtw_from_cost_matrix(c, options);
    const int w =
        static_cast<int>(std::ceil(0.1 * std::max(m, n)));  // definition of the half-width
    EXPECT_EQ(r.band_half_width, w);
    EXPECT_EQ(r.stored_cells, band_area(m, n, w));
    EXPECT_LT(r.stored_cells, static_cast<std::int64_t>(m) * n);
    for (const auto& [i, j] : r.path) {
      EXPECT_LE(std::abs(static_cast<double>(j) - static_cast<double>(i) * (n - 1) / (m - 1)),
                w + 1e-9);
    }
    checked_path_cost(r.path, c);
    // A band can only remove paths.
    EXPECT_GE(r.total_cost, dtw_from_cost_matrix(c).total_cost);
  }
}

TEST(DtwKernel, BandedEqualsFullWhenTheBandHoldsThePath) {
  // A cheap corridor along the diagonal, expensive elsewhere: the full optimum
  // lies within 2 cells of the diagonal, inside a band of half-width 6.
  const int n = 50;
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(n, n, 5.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - 2); j <= std::min(n - 1, i + 2); ++j) c(i, j) = value(rng);
  }
  const DtwResult full = dtw_from_cost_matrix(c);
  DtwOptions options;
  options.band = 0.12;  // ceil(0.12 * 50) = 6
  const DtwResult banded = dtw_from_cost_matrix(c, options);
  EXPECT_EQ(banded.path, full.path);
  EXPECT_EQ(banded.total_cost, full.total_cost);
}

TEST(DtwKernel, RefusesBadBands) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Ones(10, 1000);
  DtwOptions options;
  options.band = 0.001;  // half-width 1 cell, but the diagonal climbs 111 columns per row
  try {
    dtw_from_cost_matrix(c, options);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("too narrow"), std::string::npos) << e.what();
    // The field, not a flag: front ends word it (the CLI as --band).
    EXPECT_NE(std::string(e.what()).find("use a band of"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "band");
  }
  for (double bad : {0.0, -0.5, std::numeric_limits<double>::quiet_NaN()}) {
    options.band = bad;
    EXPECT_THROW(dtw_from_cost_matrix(c, options), Error) << bad;
  }
  options.band = 1e300;  // wider than everything: the full matrix
  EXPECT_EQ(dtw_from_cost_matrix(c, options).stored_cells, 10000);
}

TEST(DtwKernel, RefusesBadMatrices) {
  EXPECT_THROW(dtw_from_cost_matrix(Eigen::MatrixXd(0, 3)), Error);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(3, 3);
  c(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(dtw_from_cost_matrix(c), Error);
}

TEST(DtwKernel, RefusesTooManyCells) {
  DtwOptions options;
  options.max_cells = 100;
  try {
    dtw_from_cost_matrix(Eigen::MatrixXd::Zero(20, 20), options);
    FAIL() << "expected a refusal";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("400 cells"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motionsim
