// The kernel walks strips of eight rows along their anti-diagonals and
// prunes cells above the cost of the diagonal path; this checks it cell for
// cell against the plain one-row-at-a-time definition (bit-identical totals,
// identical paths), with and without pruning, on shapes that exercise every
// strip height (row counts not a multiple of eight), bands whose rows start
// and end at different columns, many ties, and matrices built so that most
// cells are pruned.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "motionsim/core/error.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "warp/dtw_band.h"
#include "warp/dtw_kernel.h"

namespace motionsim {
namespace {

struct Reference {
  double total_cost = 0.0;
  std::vector<std::pair<int, int>> path;
};

// Eq. 6 and 7 written out directly over the whole matrix: cells outside the
// band are +infinity, predecessors compared in the documented tie order
// (diagonal, up, left; strict `<`, so the earlier one wins a tie).
Reference reference_dtw(const Eigen::MatrixXd& c, const detail::DtwBand& band) {
  const double inf = std::numeric_limits<double>::infinity();
  const int m = static_cast<int>(c.rows());
  const int n = static_cast<int>(c.cols());
  Eigen::MatrixXd t = Eigen::MatrixXd::Constant(m, n, inf);
  auto at = [&](int i, int j) { return i < 0 || j < 0 ? inf : t(i, j); };
  auto in_band = [&](int i, int j) { return j >= band.lo[i] && j <= band.hi[i]; };
  // 0 diagonal, 1 up, 2 left.
  auto best_predecessor = [&](int i, int j) {
    int choice = 0;
    double best = at(i - 1, j - 1);
    if (at(i - 1, j) < best) {
      best = at(i - 1, j);
      choice = 1;
    }
    if (at(i, j - 1) < best) choice = 2;
    return choice;
  };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!in_band(i, j)) continue;
      if (i == 0 && j == 0) {
        t(0, 0) = c(0, 0);
        continue;
      }
      const int choice = best_predecessor(i, j);
      const double best = choice == 0   ? at(i - 1, j - 1)
                          : choice == 1 ? at(i - 1, j)
                                        : at(i, j - 1);
      t(i, j) = c(i, j) + best;
    }
  }
  Reference r;
  r.total_cost = t(m - 1, n - 1);
  int i = m - 1;
  int j = n - 1;
  r.path.emplace_back(i, j);
  while (i > 0 || j > 0) {
    const int choice = best_predecessor(i, j);
    if (choice != 2) --i;
    if (choice != 1) --j;
    r.path.emplace_back(i, j);
  }
  std::reverse(r.path.begin(), r.path.end());
  return r;
}

// A matrix as the kernel's cost source, written independently of the
// library's own (skewed reads: lane r at step s is row row0 + r, column
// t0 + s - r).
class TestMatrix final : public detail::DtwCostSource {
 public:
  explicit TestMatrix(const Eigen::MatrixXd& c) : c_(c) {}
  void fill_strip(int row0, int t0, int steps, double* out) const override {
    for (int s = 0; s < steps; ++s) {
      for (int r = 0; r < detail::kDtwLanes; ++r) {
        const int row = row0 + r;
        const int col = t0 + s - r;
        const bool inside = row < c_.rows() && col >= 0 && col < c_.cols();
        // Outside the matrix: garbage the kernel must ignore.
        out[detail::kDtwLanes * s + r] =
            inside ? c_(row, col) : std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  void fill_cells(const int* rows, const int* cols, int count, double* out) const override {
    for (int k = 0; k < count; ++k) out[k] = c_(rows[k], cols[k]);
  }
  bool nonnegative() const override { return c_.minCoeff() >= 0.0; }

 private:
  const Eigen::MatrixXd& c_;
};

detail::DtwBand make_band(const Eigen::MatrixXd& c, std::optional<double> band_fraction) {
  return detail::make_dtw_band(static_cast<int>(c.rows()), static_cast<int>(c.cols()),
                               band_fraction, DtwOptions{}.max_cells);
}

// Kernel with and without pruning against the definition: same additions
// in the same order, so the totals are bit-identical.
void expect_same_as_reference(const Eigen::MatrixXd& c, std::optional<double> band_fraction) {
  const detail::DtwBand band = make_band(c, band_fraction);
  const Reference expected = reference_dtw(c, band);
  const TestMatrix source(c);
  for (bool prune : {true, false}) {
    SCOPED_TRACE(prune ? "pruned" : "not pruned");
    detail::DtwRunStats stats;
    const DtwResult r = detail::run_dtw(band, source, prune, &stats);
    EXPECT_EQ(r.total_cost, expected.total_cost);
    EXPECT_EQ(r.path, expected.path);
    EXPECT_FALSE(stats.rerun);
    EXPECT_EQ(stats.pruned, prune && c.minCoeff() >= 0.0);
  }
  // The public entry point runs the same kernel.
  DtwOptions options;
  options.band = band_fraction;
  const DtwResult r = dtw_from_cost_matrix(c, options);
  EXPECT_EQ(r.total_cost, expected.total_cost);
  EXPECT_EQ(r.path, expected.path);
}

TEST(DtwStripKernel, MatchesTheDefinitionWithTies) {
  // Costs from {0, 1, 2}: most cells have tied predecessors, so any change
  // in the tie order or in which lane sees which neighbour shows up; row
  // counts 1 .. 17 cover every strip height.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 2);
  for (int m = 1; m <= 17; ++m) {
    for (int n : {1, 2, 5, 8, 11, 17, 40}) {
      Eigen::MatrixXd c(m, n);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < n; ++j) c(i, j) = value(rng);
      }
      SCOPED_TRACE(::testing::Message() << m << " x " << n);
      expect_same_as_reference(c, std::nullopt);
    }
  }
}

TEST(DtwStripKernel, MatchesTheDefinitionInABand) {
  // Bands shift from row to row, so the rows of one strip have different
  // column ranges (+infinity outside, in the kernel).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  std::uniform_int_distribution<int> tie(0, 3);
  int compared = 0;
  for (int m : {5, 9, 23, 40, 67}) {
    for (int n : {7, 23, 31, 61, 90}) {
      for (double fraction : {0.05, 0.1, 0.25, 0.5}) {
        Eigen::MatrixXd c(m, n);
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j < n; ++j) c(i, j) = tie(rng) == 0 ? 0.5 : value(rng);
        }
        SCOPED_TRACE(::testing::Message() << m << " x " << n << " band " << fraction);
        try {
          make_band(c, fraction);
        } catch (const Error&) {
          continue;  // too narrow for these lengths (RefusesBadBands covers the message)
        }
        expect_same_as_reference(c, fraction);
        ++compared;
      }
    }
  }
  // Most of the 100 shapes fit their band; make sure the comparison ran.
  EXPECT_GE(compared, 60);
}

// A cheap valley along the diagonal, slightly winding, in a landscape that
// rises steeply away from it: most cells end up above the diagonal path's
// cost, so pruning has work to do.
Eigen::MatrixXd valley(int m, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> noise(0.0, 1.0);
  Eigen::MatrixXd c(m, n);
  for (int i = 0; i < m; ++i) {
    const double s = m > 1 ? static_cast<double>(i) / (m - 1) : 0.0;
    const double centre = (n - 1) * (s + 0.02 * std::sin(6.0 * s));
    for (int j = 0; j < n; ++j) c(i, j) = 0.5 * std::abs(j - centre) + 0.3 * noise(rng);
  }
  return c;
}

TEST(DtwStripKernel, PruningSkipsMostCellsAndKeepsTheResult) {
  std::mt19937 rng(3);
  for (const auto& [m, n] : {std::pair{200, 200}, std::pair{203, 250}, std::pair{260, 190}}) {
    SCOPED_TRACE(::testing::Message() << m << " x " << n);
    const Eigen::MatrixXd c = valley(m, n, rng);
    expect_same_as_reference(c, std::nullopt);
    expect_same_as_reference(c, 0.3);
    const detail::DtwBand band = make_band(c, std::nullopt);
    detail::DtwRunStats pruned;
    detail::DtwRunStats full;
    detail::run_dtw(band, TestMatrix(c), true, &pruned);
    detail::run_dtw(band, TestMatrix(c), false, &full);
    EXPECT_TRUE(pruned.pruned);
    EXPECT_LT(pruned.cells_computed, full.cells_computed / 2)
        << pruned.cells_computed << " of " << full.cells_computed;
    EXPECT_GE(full.cells_computed, static_cast<std::int64_t>(m) * n);
  }
}

TEST(DtwStripKernel, CostsEqualToTheBoundAreKept) {
  // All zero: every cell's T is 0, exactly the diagonal path's cost, so
  // nothing may be pruned (the bound is inclusive) and ties decide it all.
  for (const auto& [m, n] : {std::pair{9, 9}, std::pair{17, 30}, std::pair{33, 12}}) {
    expect_same_as_reference(Eigen::MatrixXd::Zero(m, n), std::nullopt);
    expect_same_as_reference(Eigen::MatrixXd::Ones(m, n), std::nullopt);
  }
}

TEST(DtwStripKernel, NegativeCostsTurnPruningOff) {
  // With negative costs T can fall along a path, so no cell may be skipped.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (const auto& [m, n] : {std::pair{20, 30}, std::pair{41, 17}}) {
    Eigen::MatrixXd c(m, n);
    for (Eigen::Index k = 0; k < c.size(); ++k) c.data()[k] = value(rng);
    expect_same_as_reference(c, std::nullopt);
    expect_same_as_reference(c, 0.4);
  }
}

TEST(DtwStripKernel, ChoicesTakeTwoBitsPerCell) {
  const detail::DtwBand full =
      detail::make_dtw_band(1000, 1000, std::nullopt, DtwOptions{}.max_cells);
  // 125 strips of 1,007 steps, two bytes each.
  EXPECT_EQ(detail::dtw_choice_bytes(full), 125 * 1007 * 2);
  Eigen::MatrixXd c = Eigen::MatrixXd::Ones(16, 16);
  EXPECT_EQ(dtw_from_cost_matrix(c).stored_bytes, 2 * (16 + 7) * 2);
}

}  // namespace
}  // namespace motionsim
