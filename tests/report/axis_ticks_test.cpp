// Round tick values for the report's histogram axes (src/report/axis_ticks.h).
#include "report/axis_ticks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

namespace motionsim::detail {
namespace {

std::vector<double> ticks_of(double lo, double hi, int max_intervals = 5) {
  return nice_ticks(lo, hi, max_intervals).values;
}

void expect_ticks(double lo, double hi, const std::vector<double>& expected, double step) {
  const AxisTicks t = nice_ticks(lo, hi);
  EXPECT_DOUBLE_EQ(t.step, step) << lo << ".." << hi;
  ASSERT_EQ(t.values.size(), expected.size()) << lo << ".." << hi;
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(t.values[i], expected[i], 1e-12) << lo << ".." << hi;
}

TEST(AxisTicks, HandPickedRanges) {
  // The range the previous report labelled -0.0368, 0.0224, ...: now 0.05 steps.
  expect_ticks(-0.0368, 0.2, {-0.05, 0.0, 0.05, 0.1, 0.15, 0.2}, 0.05);
  // Overlap-like [0, 0.5]: 0.1 is the finest step with at most 5 intervals.
  expect_ticks(0.0, 0.5, {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}, 0.1);
  // Correlations bunched near 1: 0.01 would need 7 intervals (0.93..1.00), 0.02 needs 4.
  expect_ticks(0.93, 1.0, {0.92, 0.94, 0.96, 0.98, 1.0}, 0.02);
  // 0.94 / 0.02 is 46.99999999999999 in doubles: still starts at 0.94.
  expect_ticks(0.94, 1.0, {0.94, 0.96, 0.98, 1.0}, 0.02);
  expect_ticks(0.0, 1.0, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}, 0.2);
  expect_ticks(3.0, 97.0, {0.0, 20.0, 40.0, 60.0, 80.0, 100.0}, 20.0);
  expect_ticks(-1.0, 1.0, {-1.0, -0.5, 0.0, 0.5, 1.0}, 0.5);
  expect_ticks(1200.0, 4100.0, {1000.0, 2000.0, 3000.0, 4000.0, 5000.0}, 1000.0);
  // A single value is widened by 5% of itself (0.5 around 0).
  expect_ticks(1.0, 1.0, {0.95, 1.0, 1.05}, 0.05);
  expect_ticks(0.0, 0.0, {-0.5, 0.0, 0.5}, 0.5);
}

TEST(AxisTicks, NonFiniteOrReversedGiveNothing) {
  EXPECT_TRUE(ticks_of(NAN, 1.0).empty());
  EXPECT_TRUE(ticks_of(0.0, INFINITY).empty());
  EXPECT_TRUE(ticks_of(1.0, 0.0).empty());
  EXPECT_TRUE(ticks_of(-1e308, 1e308).empty());  // the span overflows
}

bool is_round_step(double step) {
  const double exponent = std::floor(std::log10(step) + 1e-9);
  const double mantissa = step / std::pow(10.0, exponent);
  return std::abs(mantissa - 1.0) < 1e-9 || std::abs(mantissa - 2.0) < 1e-9 ||
         std::abs(mantissa - 5.0) < 1e-9;
}

// The next finer round step: 5 -> 2, 2 -> 1, 1 -> 0.5.
double finer_step(double step) {
  const double exponent = std::floor(std::log10(step) + 1e-9);
  const double mantissa = std::round(step / std::pow(10.0, exponent));
  return mantissa == 1.0 ? 0.5 * step : mantissa == 2.0 ? 0.5 * step : 0.4 * step;
}

TEST(AxisTicks, RandomRangesGetRoundCoveringTicks) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const double scale = std::pow(10.0, std::floor(unit(rng) * 12.0) - 6.0);  // 1e-6 .. 1e5
    const double centre = (unit(rng) * 2.0 - 1.0) * scale * (unit(rng) < 0.3 ? 20.0 : 1.0);
    const double width = unit(rng) * scale;
    const double lo = centre - width / 2, hi = centre + width / 2;
    const int max_intervals = 2 + trial % 5;
    const AxisTicks t = nice_ticks(lo, hi, max_intervals);
    ASSERT_GE(t.values.size(), 2u);
    const int intervals = static_cast<int>(t.values.size()) - 1;
    EXPECT_LE(intervals, max_intervals);
    EXPECT_TRUE(is_round_step(t.step)) << t.step;
    // The ticks enclose the data (up to the 1e-9 step slack for quotients like 46.99999999999999).
    EXPECT_LE(t.low(), lo + 1e-9 * t.step) << lo << ".." << hi;
    EXPECT_GE(t.high(), hi - 1e-9 * t.step) << lo << ".." << hi;
    // No wasted interval at either end.
    EXPECT_GT(t.values[1], lo);
    EXPECT_LT(t.values[intervals - 1], hi);
    // The finest round step that fits: the next finer one needs more intervals.
    const double finer = finer_step(t.step);
    const double finer_intervals = std::ceil(hi / finer - 1e-9) - std::floor(lo / finer + 1e-9);
    EXPECT_GT(finer_intervals, max_intervals) << lo << ".." << hi << " step " << t.step;
    for (std::size_t i = 0; i < t.values.size(); ++i) {
      // Evenly spaced multiples of the step, printed exactly with `decimals` places.
      const double k = t.values[i] / t.step;
      EXPECT_NEAR(k, std::round(k), 1e-6);
      if (i > 0) {
        EXPECT_NEAR(t.values[i] - t.values[i - 1], t.step,
                    1e-9 * t.step + 1e-12 * std::abs(t.values[i]));
      }
      const std::string label = tick_label(t.values[i], t.decimals);
      EXPECT_NEAR(std::strtod(label.c_str(), nullptr), t.values[i], 1e-6 * t.step) << label;
      if (std::strtod(label.c_str(), nullptr) == 0.0) {
        EXPECT_EQ(label.find('-'), std::string::npos) << label;
      }
    }
  }
}

TEST(AxisTicks, Labels) {
  EXPECT_EQ(tick_label(0.05, 2), "0.05");
  EXPECT_EQ(tick_label(-0.1, 1), "-0.1");
  EXPECT_EQ(tick_label(1500.0, 0), "1500");
  EXPECT_EQ(tick_label(-1e-17, 2), "0.00");  // 3 * 0.1 - 0.3 and the like: never "-0.00"
  EXPECT_EQ(tick_label(0.0, 0), "0");
  EXPECT_EQ(tick_label(-0.0, 1), "0.0");
  // Decimals follow the step.
  EXPECT_EQ(nice_ticks(0.0, 0.5).decimals, 1);
  EXPECT_EQ(nice_ticks(0.93, 1.0).decimals, 2);
  EXPECT_EQ(nice_ticks(3.0, 97.0).decimals, 0);
}

TEST(AxisTicks, BinsSplitEachIntervalEvenly) {
  EXPECT_EQ(bins_per_interval(5, 24), 5);   // 25 bins
  EXPECT_EQ(bins_per_interval(4, 24), 10);  // 40: 5 would give only 20
  EXPECT_EQ(bins_per_interval(3, 24), 10);
  EXPECT_EQ(bins_per_interval(2, 24), 20);
  EXPECT_EQ(bins_per_interval(1, 24), 25);
  EXPECT_EQ(bins_per_interval(1, 1000), 50);  // at most 50 per interval
}

}  // namespace
}  // namespace motionsim::detail
