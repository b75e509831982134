// A search clip's features as the scorer's track: the index's own arrays
// (possibly memory-mapped), read in place.

#include "motionsim/search/search.h"

namespace motionsim {

PoseTrack clip_track(const ClipView& clip) {
  return PoseTrack::of_arrays(clip.fps, clip.frame_count, clip.joint_count, clip.rotations,
                              clip.euler_deg);
}

PoseTrack aligned_clip_track(const ClipView& library_clip,
                             std::span<const int> input_frame_of_target, double fps) {
  return PoseTrack::of_mapped_arrays(fps, library_clip.frame_count, library_clip.joint_count,
                                     library_clip.rotations, library_clip.euler_deg,
                                     input_frame_of_target);
}

}  // namespace motionsim
