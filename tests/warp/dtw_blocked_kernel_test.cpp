// The kernel accumulates several rows per column loop; this checks it cell
// for cell against the plain one-row-at-a-time definition, on shapes that
// exercise every block size (row counts not a multiple of the block) and
// bands whose rows start and end at different columns, with many ties.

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
      const double best = choice == 0 ? at(i - 1, j - 1) : choice == 1 ? at(i - 1, j) : at(i, j - 1);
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

void expect_same_as_reference(const Eigen::MatrixXd& c, std::optional<double> band_fraction) {
  DtwOptions options;
  options.band = band_fraction;
  const detail::DtwBand band =
      detail::make_dtw_band(static_cast<int>(c.rows()), static_cast<int>(c.cols()), band_fraction, options.max_cells);
  const Reference expected = reference_dtw(c, band);
  const DtwResult r = dtw_from_cost_matrix(c, options);
  // Same additions in the same order: bit-identical totals.
  EXPECT_EQ(r.total_cost, expected.total_cost);
  EXPECT_EQ(r.path, expected.path);
}

TEST(DtwBlockedKernel, MatchesTheOneRowDefinitionWithTies) {
  // Costs from {0, 1, 2}: most cells have tied predecessors, so any change
  // in the tie order or in which row sees which neighbour shows up.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 2);
  for (int m : {1, 2, 3, 4, 5, 6, 7, 8, 9, 13}) {
    for (int n : {1, 2, 5, 8, 11, 17}) {
      Eigen::MatrixXd c(m, n);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < n; ++j) c(i, j) = value(rng);
      }
      SCOPED_TRACE(testing::Message() << m << " x " << n);
      expect_same_as_reference(c, std::nullopt);
    }
  }
}

TEST(DtwBlockedKernel, MatchesTheOneRowDefinitionInABand) {
  // Bands shift from row to row, so rows of one block have different
  // column ranges (padded with +infinity in the kernel).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  std::uniform_int_distribution<int> tie(0, 3);
  int compared = 0;
  for (int m : {5, 9, 23, 40}) {
    for (int n : {7, 23, 31, 61}) {
      for (double fraction : {0.1, 0.25, 0.5}) {
        Eigen::MatrixXd c(m, n);
        for (int i = 0; i < m; ++i) {
          for (int j = 0; j < n; ++j) c(i, j) = tie(rng) == 0 ? 0.5 : value(rng);
        }
        SCOPED_TRACE(testing::Message() << m << " x " << n << " band " << fraction);
        try {
          expect_same_as_reference(c, fraction);
          ++compared;
        } catch (const Error&) {
          // Too narrow for these lengths: refused before the kernel runs
          // (RefusesBadBands covers the message).
        }
      }
    }
  }
  // Most of the 48 shapes fit their band (the narrow ones on very unequal
  // lengths do not); make sure the comparison really ran.
  EXPECT_GE(compared, 30);
}

}  // namespace
}  // namespace motionsim
