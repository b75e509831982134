#pragma once
// Number formatting shared by the Markdown and HTML reports.

#include <cmath>
#include <cstdio>
#include <string>

namespace motionsim::detail {

// `digits` decimals, "n/a" for NaN and infinities.
inline std::string format_fixed(double value, int digits = 3) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

}  // namespace motionsim::detail
