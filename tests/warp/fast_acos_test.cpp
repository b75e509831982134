#include "warp/fast_acos.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace motionsim::detail {
namespace {

TEST(FastAcos, MatchesStdAcosOnADenseGrid) {
  // Oracle: the C library's acos. 2e6 + 1 points cover both branches and the
  // switch at 0.5; fdlibm's method is accurate to about 1 ulp.
  double worst = 0.0;
  for (int i = 0; i <= 2'000'000; ++i) {
    const double x = i / 2e6;
    worst = std::max(worst, std::abs(fast_acos_unit(x) - std::acos(x)));
  }
  EXPECT_LT(worst, 1e-15);
}

TEST(FastAcos, ExactAtTheEnds) {
  // acos(1) = 0, acos(0) = pi/2, acos(0.5) = pi/3 (closed forms).
  EXPECT_EQ(fast_acos_unit(1.0), 0.0);
  EXPECT_DOUBLE_EQ(fast_acos_unit(0.0), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(fast_acos_unit(0.5), std::numbers::pi / 3);
  EXPECT_DOUBLE_EQ(fast_acos_unit(std::nextafter(0.5, 1.0)), std::acos(std::nextafter(0.5, 1.0)));
}

TEST(FastAcos, NanPassesThrough) {
  // The DTW kernel relies on NaN reaching the row sum to report bad input.
  EXPECT_TRUE(std::isnan(fast_acos_unit(std::nan(""))));
}

}  // namespace
}  // namespace motionsim::detail
