#include "motionsim/search/search_summaries.h"

#include <algorithm>

#include "search/search_bounds.h"

namespace motionsim {
namespace {

void add_boxes(const ClipView& clip, DtwCost cost, const char* box_name, const char* seg_name,
               std::vector<NamedArray>& out) {
  const int width = detail::cost_width(cost);
  const std::vector<double> prepared = detail::prepared_values(clip, cost);
  NamedArray whole{box_name, {}, true};
  detail::append_box(prepared.data(), 0, clip.frame_count - 1, clip.joint_count, width,
                     whole.values);
  // The segment boxes are summaries too: stored in the summaries section,
  // checked once when the index is opened, so that a search reading them for
  // every candidate (ordering, stage 2) does not verify every clip's data.
  NamedArray segments{seg_name, {}, true};
  for (int s = 0; s < detail::segment_count(clip.frame_count); ++s) {
    const int first = s * detail::kSegmentFrames;
    const int last = std::min(clip.frame_count, first + detail::kSegmentFrames) - 1;
    detail::append_box(prepared.data(), first, last, clip.joint_count, width, segments.values);
  }
  out.push_back(std::move(whole));
  out.push_back(std::move(segments));
}

}  // namespace

std::vector<NamedArray> search_summaries(const ClipView& clip) {
  std::vector<NamedArray> out;
  if (clip.frame_count < 1 || clip.joint_count < 1) return out;
  add_boxes(clip, DtwCost::kAngular, detail::kRotBoxName, detail::kRotSegName, out);
  add_boxes(clip, DtwCost::kPosition, detail::kPosBoxName, detail::kPosSegName, out);
  // Whole-clip boxes first, then the segments.
  std::swap(out[1], out[2]);
  // The joint cones: short segments chosen by time (docs/search.md).
  NamedArray cones{detail::kRotConeName, {}, true};
  const std::vector<double> prepared = detail::prepared_values(clip, DtwCost::kAngular);
  detail::append_cones(prepared.data(), clip.frame_count, clip.joint_count,
                       detail::cone_frames(clip.fps), cones.values);
  out.push_back(std::move(cones));
  return out;
}

ClipSummaries clip_summaries(std::span<const NamedArray> arrays) {
  ClipSummaries out;
  for (const NamedArray& a : arrays) {
    if (a.name == detail::kRotBoxName) out.rot_box = a.values;
    if (a.name == detail::kPosBoxName) out.pos_box = a.values;
    if (a.name == detail::kRotSegName) out.rot_seg = a.values;
    if (a.name == detail::kPosSegName) out.pos_seg = a.values;
    if (a.name == detail::kRotConeName) out.rot_cone = a.values;
  }
  return out;
}

std::string_view search_summaries_version() {
  return "search.v2: rot/pos boxes, whole clip and 16-frame segments; rotation cones of "
         "0.1 s segments";
}

}  // namespace motionsim
