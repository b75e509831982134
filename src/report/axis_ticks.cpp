#include "report/axis_ticks.h"

#include <cmath>
#include <cstdio>

namespace motionsim::detail {

AxisTicks nice_ticks(double lo, double hi, int max_intervals) {
  AxisTicks ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo || !std::isfinite(hi - lo)) return ticks;
  if (max_intervals < 1) max_intervals = 1;
  if (hi == lo) {
    const double pad = lo == 0.0 ? 0.5 : std::abs(lo) * 0.05;
    lo -= pad;
    hi += pad;
  }
  // Start one decade below the average interval and take the first round
  // step whose enclosing ticks fit in max_intervals.
  constexpr double kMantissas[] = {1.0, 2.0, 5.0};
  // Tolerance for quotients such as 0.94 / 0.02 = 46.999999999999993.
  constexpr double kSlack = 1e-9;
  int exponent = static_cast<int>(std::floor(std::log10((hi - lo) / max_intervals))) - 1;
  for (;; ++exponent) {
    for (double mantissa : kMantissas) {
      const double step = mantissa * std::pow(10.0, exponent);
      const double first = std::floor(lo / step + kSlack);
      const double last = std::ceil(hi / step - kSlack);
      if (last - first > max_intervals) continue;
      ticks.step = step;
      ticks.decimals = exponent < 0 ? -exponent : 0;
      for (double i = first; i <= last; i += 1.0) ticks.values.push_back(i * step);
      if (ticks.values.size() < 2) ticks.values.push_back((last + 1.0) * step);
      return ticks;
    }
  }
}

std::string tick_label(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  // "-0.00" -> "0.00": a value that rounds to zero has no sign.
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

int bins_per_interval(int intervals, int min_bins) {
  constexpr int kSplits[] = {1, 2, 4, 5, 10, 20, 25, 50};
  for (int split : kSplits) {
    if (intervals * split >= min_bins) return split;
  }
  return kSplits[std::size(kSplits) - 1];
}

}  // namespace motionsim::detail
