#include "warp/dtw_band.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "motionsim/core/error.h"

namespace motionsim::detail {
namespace {

// What one stored cell costs: the predecessor chosen, for backtracking
// (two bits: the outcomes of the two comparisons, see dtw_kernel.h).
constexpr double kBytesPerCell = 0.25;

std::int64_t floor_div(std::int64_t a, std::int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return -floor_div(-a, b); }

// Column range of row i for half-width w, by exact integer arithmetic on the
// rescaled diagonal i * (n-1) / (m-1) so rows agree on every machine.
void row_range(int i, int rows, int cols, std::int64_t w, int& out_lo, int& out_hi) {
  const std::int64_t den = rows - 1;
  const std::int64_t centre = static_cast<std::int64_t>(i) * (cols - 1);
  out_lo = static_cast<int>(std::max<std::int64_t>(0, ceil_div(centre - w * den, den)));
  out_hi = static_cast<int>(std::min<std::int64_t>(cols - 1, floor_div(centre + w * den, den)));
}

// A monotone path can step from row i-1 to row i only if row i starts at
// most one column after row i-1 ends.
bool band_connects(int rows, int cols, std::int64_t w) {
  int prev_hi = 0;
  for (int i = 0; i < rows; ++i) {
    int lo = 0;
    int hi = 0;
    row_range(i, rows, cols, w, lo, hi);
    if (lo > hi) return false;
    if (i > 0 && lo > prev_hi + 1) return false;
    prev_hi = hi;
  }
  return true;
}

std::int64_t minimal_connecting_width(int rows, int cols) {
  std::int64_t low = 0;
  std::int64_t high = std::max(rows, cols);  // always connects
  while (low < high) {
    const std::int64_t mid = low + (high - low) / 2;
    if (band_connects(rows, cols, mid)) {
      high = mid;
    } else {
      low = mid + 1;
    }
  }
  return low;
}

// A band fraction rounded up to two significant digits, for messages.
std::string suggest_fraction(double fraction, bool round_up) {
  if (!(fraction > 0.0)) return "0";
  const double scale = std::pow(10.0, 1 - static_cast<int>(std::floor(std::log10(fraction))));
  const double rounded =
      (round_up ? std::ceil(fraction * scale) : std::floor(fraction * scale)) / scale;
  char text[32];
  std::snprintf(text, sizeof text, "%.2g", rounded);
  return text;
}

std::string dims(int rows, int cols) {
  return std::to_string(rows) + " x " + std::to_string(cols) + " frames";
}

}  // namespace

std::string format_bytes(double bytes) {
  char text[48];
  constexpr double kMiB = 1024.0 * 1024.0;
  constexpr double kGiB = kMiB * 1024.0;
  if (bytes >= kGiB) {
    std::snprintf(text, sizeof text, "%.1f GiB", bytes / kGiB);
  } else {
    std::snprintf(text, sizeof text, "%.1f MiB", bytes / kMiB);
  }
  return text;
}

DtwBand make_dtw_band(int rows, int cols, std::optional<double> band, std::int64_t max_cells) {
  if (rows < 1 || cols < 1) throw_invalid_argument("DTW needs at least one frame in each clip");
  DtwBand out;
  out.rows = rows;
  out.cols = cols;
  const int longer = std::max(rows, cols);
  std::int64_t w = longer;  // covers everything
  if (band) {
    if (!(*band > 0.0) || std::isnan(*band)) {
      throw_invalid_field("band",
                          "the DTW band must be a positive fraction of the longer clip, got " +
                              std::to_string(*band));
    }
    const double cells = std::ceil(*band * static_cast<double>(longer));
    w = cells >= static_cast<double>(longer) ? longer : static_cast<std::int64_t>(cells);
    out.half_width = static_cast<int>(w);
  }
  const bool whole = rows == 1 || cols == 1;
  if (!whole && band && !band_connects(rows, cols, w)) {
    const std::int64_t need = minimal_connecting_width(rows, cols);
    throw_invalid_field(
        "band", "DTW band " + suggest_fraction(*band, false) + " (half-width " + std::to_string(w) +
                    " frames) is too narrow to connect the first and last frames of clips of " +
                    dims(rows, cols) + "; use a band of " +
                    suggest_fraction(static_cast<double>(need) / longer, true) + " or wider");
  }
  out.lo.resize(static_cast<std::size_t>(rows));
  out.hi.resize(static_cast<std::size_t>(rows));
  out.offset.resize(static_cast<std::size_t>(rows));
  std::int64_t total = 0;
  for (int i = 0; i < rows; ++i) {
    if (whole || w >= longer) {
      out.lo[i] = 0;
      out.hi[i] = cols - 1;
    } else {
      row_range(i, rows, cols, w, out.lo[i], out.hi[i]);
    }
    out.offset[i] = total;
    total += out.hi[i] - out.lo[i] + 1;
  }
  out.cells = total;
  if (total > max_cells) {
    const std::string need = format_bytes(static_cast<double>(total) * kBytesPerCell);
    // The widest band whose area fits: about rows * (2w + 1) cells.
    const double fit_w = (static_cast<double>(max_cells) / rows - 1.0) / 2.0;
    const double fit = fit_w / longer;
    const bool fit_connects =
        fit_w >= 1.0 && band_connects(rows, cols, static_cast<std::int64_t>(fit_w));
    std::string advice = fit_connects ? "a band of " + suggest_fraction(fit, false) + " or narrower"
                                      : "shorter clips (no band connecting their ends fits)";
    if (band) {
      throw_invalid_field("band", "DTW of " + dims(rows, cols) + " with band " +
                                      suggest_fraction(*band, false) + " needs " + need + " (" +
                                      std::to_string(total) + " cells, over the limit of " +
                                      std::to_string(max_cells) + "); use " + advice);
    }
    throw_invalid_field("band", "DTW of " + dims(rows, cols) + " without a band needs " + need +
                                    " (" + std::to_string(total) + " cells, over the limit of " +
                                    std::to_string(max_cells) + "); use " + advice +
                                    " to store only a band around the diagonal");
  }
  return out;
}

}  // namespace motionsim::detail
