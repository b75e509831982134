#pragma once
// Uniform time warping (UTW): resampling a clip to a given frame count.

#include <optional>
#include <string_view>

#include "motionsim/core/motion.h"

namespace motionsim {

enum class UtwMode : unsigned char {
  // Rotations by slerp, translations and authored Euler channels linearly.
  kSlerp,
  // Authored Euler channels linearly, rotations rebuilt from them (what
  // resampling a file's animation curves does); needs has_euler().
  kEuler,
};

std::string_view utw_mode_name(UtwMode mode);  // "slerp" / "euler"
std::optional<UtwMode> parse_utw_mode(std::string_view name);

// Frame i of the result samples the input at time i * (n_in - 1) / (n_out - 1)
// (first and last frames coincide). The frame rate is scaled so the duration
// is kept. Throws Error(kInvalidArgument) for frame_count < 1 and Error(kIncompatible)
// for kEuler on a motion without Euler channels.
Motion resample_uniform(const Motion& motion, int frame_count, UtwMode mode = UtwMode::kSlerp);

}  // namespace motionsim
