#pragma once
// What a search reads of its library, typed: each clip's view (ClipView:
// quaternions, positions, Euler angles) and the summaries an index stores for
// it (boxes, segment boxes), and the one place where a clip's feature data is
// checked before it is first read. Replaces lookups of arrays by name and
// verifier callbacks: the engines ask for `summaries(i)` and `features(i)`.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "motionsim/search/clip_features.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim {

class MotionIndex;
namespace detail {
class FloatConeCache;
}

// The search summaries of one clip (search_summaries, docs/search.md
// "Summaries"); an empty span means absent: the engine computes it from the
// clip's features.
struct ClipSummaries {
  std::span<const double> rot_box;  // whole-clip box of the normalized quaternions, 8 J values
  std::span<const double> pos_box;  // whole-clip box of the positions, 6 J values
  std::span<const double> rot_seg;  // per-segment boxes, segment-major, 8 J values each
  std::span<const double> pos_seg;  // per-segment boxes, 6 J values each
  // Joint cones of about 0.1 s segments (detail::cone_frames), 6 J values each.
  std::span<const double> rot_cone;
};

class SearchLibrary {
 public:
  // Clips in memory (their features trusted), with optional summaries (one
  // per clip, or none). The spans must outlive the library.
  SearchLibrary(std::span<const ClipView> clips, std::span<const ClipSummaries> summaries = {});
  // The clips of an open index, its stored summaries by array id (looked up
  // once), each summary array verified against its checksum the first time
  // summaries(i) asks for it, each part of a clip's data the first time
  // features(i) (or, for an index that keeps segment boxes beside the clip
  // data, summaries(i)) asks for it. `index` must outlive the library.
  explicit SearchLibrary(const MotionIndex& index);

  std::size_t size() const { return clips_.size(); }
  bool empty() const { return clips_.empty(); }
  // Every clip's view: the directory fields (name, path, fps, frames,
  // joints) are safe to read; an index's feature values are not verified.
  std::span<const ClipView> clips() const { return clips_; }
  const ClipView& clip(std::size_t i) const { return clips_[i]; }
  // Clip i's summaries (all empty when the library has none), all verified.
  const ClipSummaries& summaries(std::size_t i) const;
  // The same, with only what a search under `cost` reads verified: the
  // rotation boxes (angular) or the position boxes (position).
  const ClipSummaries& summaries(std::size_t i, DtwCost cost) const;
  // Clip i with its feature data checked; throws Error(kCorruptInput) naming
  // the index and the clip when its checksum does not match.
  const ClipView& features(std::size_t i) const;
  // Clip i with only what a DTW under `cost` reads checked: its rotations
  // (angular) or positions (position). Its other arrays are not to be read.
  const ClipView& features(std::size_t i, DtwCost cost) const;

  // Clip i's joint cones (summaries(i, angular).rot_cone) as floats, which
  // they are: converted the first time and kept while this library (or a
  // slice of it) lives, for the single-precision cone stage. Empty when the
  // clip has no stored cones, or while another thread converts them.
  std::span<const float> cones_as_floats(std::size_t i) const;
  // Counts an angular search of this library (or a slice of it) and says
  // whether it is not the first: the engine reads cones_as_floats only then
  // (a single query would pay for a copy it never reads again).
  bool count_search() const;

  // Clips [begin, end) as a library of their own (clip 0 is clip `begin`).
  SearchLibrary slice(std::size_t begin, std::size_t end) const;

 private:
  SearchLibrary() = default;
  void verify(std::size_t i, unsigned parts) const;

  std::shared_ptr<const void> owned_;  // an index's views and summaries
  // The cones as floats, by clip number of the library this one is a slice of.
  std::shared_ptr<detail::FloatConeCache> cone_cache_;
  std::span<const ClipView> clips_;
  std::span<const ClipSummaries> summaries_;
  const MotionIndex* index_ = nullptr;
  std::size_t offset_ = 0;              // index clip number of clip 0
  bool summaries_need_verify_ = false;  // segment boxes stored in the clip data
  // The index's array ids of rot_box, pos_box, rot_seg, pos_seg, rot_cone (-1: absent).
  static constexpr int kSummaryArrays = 5;
  long array_ids_[kSummaryArrays] = {-1, -1, -1, -1, -1};
};

}  // namespace motionsim
