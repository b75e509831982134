#pragma once
// Where the DTW band lets each query frame meet a library clip, one
// geometry per distinct library length, built when a candidate of that
// length first needs one: a real library has hundreds of lengths, and most
// belong only to clips the first bound prunes (docs/search.md, "Clip mode").

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "warp/dtw_band.h"

namespace motionsim::detail::clip_mode {

// For one library length: rows W(j) = [row_lo[j], row_hi[j]].
struct BandGeometry {
  bool usable = false;
  DtwBand band;
  std::vector<int> row_lo, row_hi;
  // Library segments covering W(j), and groups of consecutive query frames
  // with the same segment range.
  std::vector<int> seg_lo, seg_hi;
  // Library segments covering the windows of each query segment's frames.
  std::vector<int> qseg_lo, qseg_hi;
};

// The geometry of a library clip of m frames against a query of n frames
// (usable = false when no path fits the band).
BandGeometry make_geometry(int m, int n, std::optional<double> band);

// Whether a clip of m frames certainly has a geometry against n query
// frames, from the band's half-width alone: every row nonempty and meeting
// the one before, and the cells within the limit (a sufficient condition;
// docs/search.md). False says only "build it to know".
bool certainly_usable(int m, int n, std::optional<double> band);

class BandGeometries {
 public:
  // `lengths`: the library's clip lengths, in any order, repeats allowed.
  BandGeometries(std::vector<int> lengths, int query_frames, std::optional<double> band);

  // Whether a clip of `length` frames (one of the lengths: any other is a
  // caller's error, not checked here) has a path
  // inside the band; its geometry was built here only when the half-width
  // alone could not tell.
  bool usable(int length) const { return slots_[slot_of(length)].usable; }

  // The geometry of a clip of `length` frames, built on first use; safe
  // from several threads at once.
  const BandGeometry& at(int length);

 private:
  // Built once under its mutex; `ready` (acquire) says it may be read
  // without it.
  struct Slot {
    std::atomic<bool> ready{false};
    std::mutex building;
    bool usable = false;
    BandGeometry geometry;
  };
  std::size_t slot_of(int length) const;

  std::vector<int> lengths_;         // sorted, distinct
  std::vector<int> slot_by_length_;  // length - shortest -> slot (-1: no clip has it)
  std::unique_ptr<Slot[]> slots_;
  int query_frames_;
  std::optional<double> band_;
};

}  // namespace motionsim::detail::clip_mode
