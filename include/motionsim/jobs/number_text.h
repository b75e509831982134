#pragma once
// Numbers for people, as every job's text output and the CLI print them.

#include <cstdint>
#include <string>

namespace motionsim {

// `digits` significant digits, no exponent for ordinary magnitudes
// (1e-4 <= |value| < 1e7); "nan", "inf", "-inf".
std::string format_number(double value, int digits = 4);

// "512 bytes", "1.23 kB", "4.56 MB", "7.89 GB" (decimal units, 3 digits).
std::string format_byte_size(std::uint64_t bytes);

// `decimals` digits after the point.
std::string format_fixed_decimals(double value, int decimals);

}  // namespace motionsim
