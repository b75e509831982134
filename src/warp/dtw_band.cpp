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

// The column ranges of rows 0, 1, ... for half-width w: row i keeps
// [ceil(c_i) - w, floor(c_i) + w] clamped to the matrix, c_i = i (n-1) /
// (m-1) the rescaled diagonal, by exact integer arithmetic so that rows
// agree on every machine. The quotient and remainder of c_i advance by
// those of (n-1) / (m-1), so that a row costs no division (make_dtw_band
// runs once per library length and query).
class RowRanges {
 public:
  RowRanges(int rows, int cols, std::int64_t w)
      : den_(rows - 1),
        cols_(cols),
        w_(w),
        step_q_((cols - 1) / den_),
        step_r_((cols - 1) % den_) {}
  // The range of the current row, then on to the next.
  void next(int& out_lo, int& out_hi) {
    const std::int64_t ceil = q_ + (r_ != 0 ? 1 : 0);
    out_lo = static_cast<int>(std::max<std::int64_t>(0, ceil - w_));
    out_hi = static_cast<int>(std::min<std::int64_t>(cols_ - 1, q_ + w_));
    q_ += step_q_;
    r_ += step_r_;
    if (r_ >= den_) {
      r_ -= den_;
      ++q_;
    }
  }

 private:
  std::int64_t den_;
  std::int64_t cols_;
  std::int64_t w_;
  std::int64_t step_q_;
  std::int64_t step_r_;
  std::int64_t q_ = 0;
  std::int64_t r_ = 0;
};

// A monotone path can step from row i-1 to row i only if row i is
// nonempty and starts at most one column after row i-1 ends.
bool row_meets_previous(int i, int lo, int hi, int previous_hi) {
  return lo <= hi && (i == 0 || lo <= previous_hi + 1);
}

bool rows_connect(const int* lo, const int* hi, int rows) {
  for (int i = 0; i < rows; ++i) {
    if (!row_meets_previous(i, lo[i], hi[i], i > 0 ? hi[i - 1] : 0)) return false;
  }
  return true;
}

bool band_connects(int rows, int cols, std::int64_t w) {
  if (rows == 1 || cols == 1) return true;  // kept whole
  RowRanges ranges(rows, cols, w);
  int previous_hi = 0;
  for (int i = 0; i < rows; ++i) {
    int lo = 0;
    int hi = 0;
    ranges.next(lo, hi);
    if (!row_meets_previous(i, lo, hi, previous_hi)) return false;
    previous_hi = hi;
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

std::int64_t dtw_half_width(int rows, int cols, double band) {
  const std::int64_t longer = std::max(rows, cols);
  const double cells = std::ceil(band * static_cast<double>(longer));
  return cells >= static_cast<double>(longer) ? longer : static_cast<std::int64_t>(cells);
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
    w = dtw_half_width(rows, cols, *band);
    out.half_width = static_cast<int>(w);
  }
  const bool whole = rows == 1 || cols == 1;
  out.lo.resize(static_cast<std::size_t>(rows));
  out.hi.resize(static_cast<std::size_t>(rows));
  if (whole || w >= longer) {
    std::fill(out.lo.begin(), out.lo.end(), 0);
    std::fill(out.hi.begin(), out.hi.end(), cols - 1);
  } else {
    RowRanges ranges(rows, cols, w);
    for (int i = 0; i < rows; ++i) ranges.next(out.lo[i], out.hi[i]);
  }
  if (!whole && band && !rows_connect(out.lo.data(), out.hi.data(), rows)) {
    const std::int64_t need = minimal_connecting_width(rows, cols);
    throw_invalid_field(
        "band", "DTW band " + suggest_fraction(*band, false) + " (half-width " + std::to_string(w) +
                    " frames) is too narrow to connect the first and last frames of clips of " +
                    dims(rows, cols) + "; use a band of " +
                    suggest_fraction(static_cast<double>(need) / longer, true) + " or wider");
  }
  out.offset.resize(static_cast<std::size_t>(rows));
  std::int64_t total = 0;
  for (int i = 0; i < rows; ++i) {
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
