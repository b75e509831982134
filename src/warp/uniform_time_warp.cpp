#include "motionsim/warp/uniform_time_warp.h"

#include <cstdint>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

// a + t (b - a): exactly a at t = 0 and wherever a == b (a constant channel
// stays bit-identical).
Eigen::Vector3d lerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  return a + t * (b - a);
}

}  // namespace

std::string_view utw_mode_name(UtwMode mode) { return mode == UtwMode::kEuler ? "euler" : "slerp"; }

std::optional<UtwMode> parse_utw_mode(std::string_view name) {
  if (name == "slerp") return UtwMode::kSlerp;
  if (name == "euler") return UtwMode::kEuler;
  return std::nullopt;
}

Motion resample_uniform(const Motion& motion, int frame_count, UtwMode mode) {
  if (frame_count < 1)
    throw_invalid_argument("resampling needs at least one frame, got " +
                           std::to_string(frame_count));
  if (mode == UtwMode::kEuler && !motion.has_euler()) {
    throw_incompatible("Euler resampling needs authored Euler channels, and this motion has none");
  }
  const int n_in = motion.frame_count();
  // Keep the duration: (n_out - 1) / fps_out = (n_in - 1) / fps_in.
  const double fps =
      (n_in > 1 && frame_count > 1)
          ? motion.fps() * static_cast<double>(frame_count - 1) / static_cast<double>(n_in - 1)
          : motion.fps();
  Motion out(motion.skeleton_ptr(), fps, frame_count, motion.has_euler());
  const int joints = motion.joint_count();
  const std::int64_t den = frame_count > 1 ? frame_count - 1 : 1;
  for (int i = 0; i < frame_count; ++i) {
    // Sample time i (n_in - 1) / (n_out - 1) split exactly into a frame and
    // a fraction, so that samples landing on input frames copy them.
    const std::int64_t num = static_cast<std::int64_t>(i) * (n_in - 1);
    const int f0 = static_cast<int>(num / den);
    const double t = static_cast<double>(num % den) / static_cast<double>(den);
    const int f1 = t > 0.0 ? f0 + 1 : f0;
    for (int j = 0; j < joints; ++j) {
      out.translation(i, j) = lerp(motion.translation(f0, j), motion.translation(f1, j), t);
      if (!motion.has_euler()) {
        out.rotation(i, j) = motion.rotation(f0, j).slerp(t, motion.rotation(f1, j));
        continue;
      }
      const EulerAngles angles{lerp(motion.euler(f0, j).xyz_deg, motion.euler(f1, j).xyz_deg, t)};
      if (mode == UtwMode::kEuler) {
        out.set_euler(i, j, angles);
      } else {
        out.euler(i, j) = angles;
        // Eigen's slerp takes the short arc (it flips one side when the dot
        // product is negative).
        out.rotation(i, j) = motion.rotation(f0, j).slerp(t, motion.rotation(f1, j));
      }
    }
  }
  return out;
}

}  // namespace motionsim
