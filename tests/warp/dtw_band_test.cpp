// The band's rows against the definition |j - i (n-1)/(m-1)| <= w, computed
// here with exact rational comparisons, cell by cell.

#include "warp/dtw_band.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim::detail {
namespace {

// Whether cell (i, j) is within w of the diagonal: |j (m-1) - i (n-1)| <=
// w (m-1), in integers.
bool in_band(int i, int j, int rows, int cols, std::int64_t w) {
  const std::int64_t den = rows - 1;
  const std::int64_t offset = static_cast<std::int64_t>(j) * den - std::int64_t{i} * (cols - 1);
  return (offset < 0 ? -offset : offset) <= w * den;
}

TEST(DtwBand, RowsAreTheCellsWithinTheHalfWidthOfTheDiagonal) {
  int checked = 0;
  for (int rows = 2; rows <= 61; rows += 3) {
    for (int cols = 2; cols <= 67; cols += 5) {
      for (const double fraction : {0.05, 0.1, 0.2, 0.5}) {
        DtwBand band;
        try {
          band = make_dtw_band(rows, cols, fraction, std::int64_t{1} << 40);
        } catch (const Error&) {
          continue;  // too narrow to connect: refused, as tested below
        }
        const int longer = std::max(rows, cols);
        const std::int64_t w = band.half_width;
        ASSERT_GE(w, 1);
        ASSERT_LE(w, longer);
        std::int64_t cells = 0;
        for (int i = 0; i < rows; ++i) {
          int lo = cols;
          int hi = -1;
          for (int j = 0; j < cols; ++j) {
            if (!in_band(i, j, rows, cols, w)) continue;
            lo = std::min(lo, j);
            hi = std::max(hi, j);
          }
          ASSERT_EQ(band.lo[i], lo)
              << rows << " x " << cols << " band " << fraction << " row " << i;
          ASSERT_EQ(band.hi[i], hi)
              << rows << " x " << cols << " band " << fraction << " row " << i;
          ASSERT_EQ(band.offset[i], cells);
          cells += hi - lo + 1;
        }
        EXPECT_EQ(band.cells, cells);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(DtwBand, ABandTooNarrowToConnectIsRefusedWithTheWidthThatWould) {
  // 100 x 10 with half-width 1: row i's centre moves by 9/99 of a column,
  // so every row keeps 2-3 columns and they connect; 10 x 100 with
  // half-width ceil(0.01 * 100) = 1 keeps 3 of the 11 columns a row
  // advances by, and does not.
  EXPECT_NO_THROW(make_dtw_band(100, 10, 0.01, std::int64_t{1} << 40));
  try {
    make_dtw_band(10, 100, 0.01, std::int64_t{1} << 40);
    FAIL() << "a band that does not connect was accepted";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("too narrow to connect"), std::string::npos) << message;
    EXPECT_NE(message.find("use a band of"), std::string::npos) << message;
  }
}

TEST(DtwBand, ASingleRowOverTheCellLimitIsRefusedNotDividedByZero) {
  try {
    make_dtw_band(1, 1000, 0.1, 100);
    FAIL() << "a band over the cell limit was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motionsim::detail
