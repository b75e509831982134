#include <limits>
#include <ostream>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/warp/dynamic_time_warp.h"

namespace motionsim {

Motion apply_time_warp(const Motion& input, const DtwResult& warp, double target_fps) {
  const auto& source = warp.input_frame_of_target;
  if (source.empty()) throw_invalid_argument("time warp has no target frames");
  if (source.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw_resource_limit({}, "time warp is too long");
  for (std::size_t j = 0; j < source.size(); ++j) {
    if (source[j] < 0 || source[j] >= input.frame_count()) {
      throw_invalid_argument("time warp maps target frame " + std::to_string(j) +
                             " to input frame " + std::to_string(source[j]) +
                             ", but the input has " + std::to_string(input.frame_count()) +
                             " frames");
    }
  }
  const int frames = static_cast<int>(source.size());
  Motion out(input.skeleton_ptr(), target_fps, frames, input.has_euler());
  const int joints = input.joint_count();
  for (int f = 0; f < frames; ++f) {
    const int from = source[f];
    for (int j = 0; j < joints; ++j) {
      out.rotation(f, j) = input.rotation(from, j);
      out.translation(f, j) = input.translation(from, j);
      if (input.has_euler()) out.euler(f, j) = input.euler(from, j);
    }
  }
  return out;
}

void write_warp_path_csv(const DtwResult& warp, std::ostream& out) {
  out << "target_frame,input_frame\n";
  for (const auto& [input_frame, target_frame] : warp.path)
    out << target_frame << ',' << input_frame << '\n';
}

}  // namespace motionsim
