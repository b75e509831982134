#include "motionsim/jobs/number_text.h"

#include <cmath>
#include <sstream>

namespace motionsim {

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  const double magnitude = std::abs(value);
  if (magnitude != 0.0 && (magnitude < 1e-4 || magnitude >= 1e7)) {
    out.precision(digits - 1);
    out << std::scientific << value;
  } else {
    out.precision(digits);
    out << value;
  }
  return out.str();
}

std::string format_byte_size(std::uint64_t bytes) {
  const double value = static_cast<double>(bytes);
  if (bytes >= 1000ULL * 1000 * 1000) return format_number(value / 1e9, 3) + " GB";
  if (bytes >= 1000ULL * 1000) return format_number(value / 1e6, 3) + " MB";
  if (bytes >= 1000ULL) return format_number(value / 1e3, 3) + " kB";
  return std::to_string(bytes) + " bytes";
}

std::string format_fixed_decimals(double value, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

}  // namespace motionsim
