#pragma once
// Which cells of the m x n DTW matrix are computed and stored.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace motionsim::detail {

// Row i keeps the columns lo[i] .. hi[i] (inclusive); its cells are stored
// from offset[i] in a flat array of `cells` entries. lo and hi never
// decrease from one row to the next.
struct DtwBand {
  int rows = 0;
  int cols = 0;
  int half_width = -1;  // -1: no band
  std::vector<int> lo;
  std::vector<int> hi;
  std::vector<std::int64_t> offset;
  std::int64_t cells = 0;
};

// Without `band`: every cell. With it: |j - i (n-1)/(m-1)| <= w, w =
// ceil(band * max(m, n)). A single row or column has only one path and is
// kept whole. Throws Error(kInvalidArgument) for a band that is not a positive number,
// one too narrow to connect (0, 0) with (m-1, n-1), or more cells than
// max_cells (saying the memory that would take).
DtwBand make_dtw_band(int rows, int cols, std::optional<double> band, std::int64_t max_cells);

// The band's half-width w = ceil(band * max(rows, cols)), at most the longer
// clip (which keeps every cell), for a positive band.
std::int64_t dtw_half_width(int rows, int cols, double band);

// "512.0 MiB", "4.8 GiB".
std::string format_bytes(double bytes);

}  // namespace motionsim::detail
