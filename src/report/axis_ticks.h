#pragma once
// Round axis ticks for the report's plots: steps of 1, 2 or 5 times a power
// of ten, the first tick at or below the data and the last at or above it.

#include <string>
#include <vector>

namespace motionsim::detail {

struct AxisTicks {
  std::vector<double> values;  // ascending, values[i] = (first + i) * step
  double step = 0.0;
  int decimals = 0;  // enough to print every tick exactly: 0.05 -> 2
  double low() const { return values.front(); }
  double high() const { return values.back(); }
};

// Ticks enclosing [lo, hi] with at most `max_intervals` (>= 1) intervals,
// the finest round step that allows it. lo == hi is widened to a small range
// around the value. Empty when lo or hi is not finite or hi < lo.
AxisTicks nice_ticks(double lo, double hi, int max_intervals = 5);

// "0.05", "-0.1", "0", "1500": `decimals` places, never "-0".
std::string tick_label(double value, int decimals);

// Histogram bins over the ticks' range: a whole number of bins per tick
// interval (1, 2, 4, 5, 10, 20, 25 or 50), the fewest giving at least
// `min_bins` bins in total, so bin edges fall on round values too.
int bins_per_interval(int intervals, int min_bins);

}  // namespace motionsim::detail
