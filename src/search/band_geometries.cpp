// The band geometries of one query (band_geometries.h).

#include "search/band_geometries.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "motionsim/core/error.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "search/search_bounds.h"

namespace motionsim::detail::clip_mode {

BandGeometry make_geometry(int m, int n, std::optional<double> band) {
  BandGeometry g;
  try {
    g.band = make_dtw_band(m, n, band, DtwOptions{}.max_cells);
  } catch (const Error&) {
    return g;  // no path inside the band, or too many cells: the clip is skipped
  }
  g.usable = true;
  // The band's row ends never decrease and every column is in some row (the
  // band connects (0, 0) to (m-1, n-1)), so column j's rows are an interval:
  // from the first row whose hi reaches j to the last row whose lo is at
  // most j. Two pointers, O(m + n) instead of a pass over every cell.
  g.row_lo.assign(n, m);
  g.row_hi.assign(n, -1);
  int first_row = 0;
  int last_row = 0;
  for (int j = 0; j < n; ++j) {
    while (first_row < m && g.band.hi[first_row] < j) ++first_row;
    while (last_row + 1 < m && g.band.lo[last_row + 1] <= j) ++last_row;
    g.row_lo[j] = first_row;
    g.row_hi[j] = last_row;
  }
  g.seg_lo.resize(n);
  g.seg_hi.resize(n);
  for (int j = 0; j < n; ++j) {
    g.seg_lo[j] = g.row_lo[j] / kSegmentFrames;
    g.seg_hi[j] = g.row_hi[j] / kSegmentFrames;
  }
  for (int s = 0; s < segment_count(n); ++s) {
    const int first = s * kSegmentFrames;
    const int last = std::min(n, first + kSegmentFrames) - 1;
    int lo = m;
    int hi = 0;
    for (int j = first; j <= last; ++j) {
      lo = std::min(lo, g.seg_lo[j]);
      hi = std::max(hi, g.seg_hi[j]);
    }
    g.qseg_lo.push_back(lo);
    g.qseg_hi.push_back(hi);
  }
  return g;
}

bool certainly_usable(int m, int n, std::optional<double> band) {
  if (m < 1 || n < 1) return false;
  // make_dtw_band's half-width, all of the longer clip without a band.
  const std::int64_t longer = std::max(m, n);
  std::int64_t w = longer;
  if (band) {
    if (!(*band > 0.0) || std::isnan(*band)) return false;
    w = dtw_half_width(m, n, *band);
  }
  const bool whole = m == 1 || n == 1 || w >= longer;
  // Every row keeps at most min(n, 2 w + 1) columns.
  const std::int64_t width = whole ? n : std::min<std::int64_t>(n, 2 * w + 1);
  if (static_cast<std::int64_t>(m) * width > DtwOptions{}.max_cells) return false;
  if (whole) return true;
  // Row i keeps [ceil(c_i) - w, floor(c_i) + w] (clamped), c_i = i s, s =
  // (n-1)/(m-1): nonempty for w >= 1, and it meets row i-1 when ceil(c_i) <=
  // floor(c_{i-1}) + 2 w + 1; ceil(c_i) - floor(c_{i-1}) is an integer below
  // s + 2, so at most ceil(s) + 1, and ceil(s) <= 2 w suffices.
  const std::int64_t step = (static_cast<std::int64_t>(n) - 1 + (m - 2)) / (m - 1);
  return w >= 1 && step <= 2 * w;
}

BandGeometries::BandGeometries(std::vector<int> lengths, int query_frames,
                               std::optional<double> band)
    : lengths_(std::move(lengths)), query_frames_(query_frames), band_(band) {
  std::sort(lengths_.begin(), lengths_.end());
  lengths_.erase(std::unique(lengths_.begin(), lengths_.end()), lengths_.end());
  slots_ = std::make_unique<Slot[]>(lengths_.size());
  // A direct table from length to slot unless the lengths span more than
  // 2^24 frames (a clip that long is over the cell limit anyway): then a
  // binary search.
  if (!lengths_.empty() && lengths_.back() - lengths_.front() < (1 << 24)) {
    slot_by_length_.assign(static_cast<std::size_t>(lengths_.back() - lengths_.front()) + 1, -1);
    for (std::size_t l = 0; l < lengths_.size(); ++l)
      slot_by_length_[lengths_[l] - lengths_.front()] = static_cast<int>(l);
  }
  for (std::size_t l = 0; l < lengths_.size(); ++l) {
    if (certainly_usable(lengths_[l], query_frames_, band_)) {
      slots_[l].usable = true;
    } else {
      slots_[l].usable = at(lengths_[l]).usable;
    }
  }
}

std::size_t BandGeometries::slot_of(int length) const {
  if (!slot_by_length_.empty())
    return static_cast<std::size_t>(slot_by_length_[length - lengths_.front()]);
  return static_cast<std::size_t>(std::lower_bound(lengths_.begin(), lengths_.end(), length) -
                                  lengths_.begin());
}

const BandGeometry& BandGeometries::at(int length) {
  Slot& slot = slots_[slot_of(length)];
  if (!slot.ready.load(std::memory_order_acquire)) {
    const std::lock_guard<std::mutex> lock(slot.building);
    if (!slot.ready.load(std::memory_order_relaxed)) {
      slot.geometry = make_geometry(length, query_frames_, band_);
      slot.ready.store(true, std::memory_order_release);
    }
  }
  return slot.geometry;
}

}  // namespace motionsim::detail::clip_mode
