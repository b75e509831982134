#pragma once
// What the search engine precomputes per clip when a clip enters an index
// (envelopes, per-joint extremes, first and last frames: whatever its lower
// bounds need), stored by the index as named auxiliary arrays so that the
// container format does not change when the engine's bounds do.
//
// Owned by the search engine (issue 11); the index only stores what this
// returns. The arrays (docs/search.md, "Summaries"), all of the normalized
// quaternions in Eigen's (x, y, z, w) order and of the root-relative
// positions, exactly as the DTW cost reads them:
//  - "search.v1.rot_box" (summary): per joint, the component-wise minimum
//    (4 values) then maximum (4) over the whole clip: 8 J values;
//  - "search.v1.pos_box" (summary): the same for positions: 6 J values;
//  - "search.v1.rot_seg" (summary): the same boxes per segment of 16 frames
//    (the last segment may be shorter): ceil(frames / 16) * 8 J values,
//    segment-major;
//  - "search.v1.pos_seg" (summary): ceil(frames / 16) * 6 J values;
//  - "search.v2.rot_cone" (summary): per segment of L = round(0.1 s x fps)
//    frames (1 to 16; 4 without a frame rate) and joint, a centre quaternion
//    (4 values) then cos and sin of the radius that holds the segment's
//    frames: ceil(frames / L) * 6 J values, segment-major.

#include <string>
#include <string_view>
#include <vector>

#include "motionsim/search/clip_features.h"
#include "motionsim/search/search_library.h"

namespace motionsim {

// One auxiliary array of one clip.
struct NamedArray {
  std::string name;  // non-empty, at most 255 bytes, unique per clip
  std::vector<double> values;
  // true: the index stores this array in its summaries section, all clips'
  // values together, verified as a whole when first read and, when every
  // clip has the array with the same length, laid out contiguously across
  // clips (MotionIndex::summary). Meant for small per-clip values a first
  // cheap bound reads for every clip. false: stored beside the clip's
  // features (the block's auxiliary-arrays part), verified on first access.
  bool summary = false;
};

// The arrays to store for `clip`. Deterministic: the same clip always gives
// the same arrays (names, order, values).
std::vector<NamedArray> search_summaries(const ClipView& clip);

// The search's typed view of such arrays (by their names; spans into
// `arrays`, which must outlive it): what a SearchLibrary of clips in memory
// is given.
ClipSummaries clip_summaries(std::span<const NamedArray> arrays);

// Names what search_summaries computes; stored in every index so that an
// engine can tell whether an index's arrays are the ones it expects (an index
// built by an older build may hold other arrays, or none).
std::string_view search_summaries_version();

}  // namespace motionsim
