#pragma once
// Loading a motion file of any supported format, chosen by extension.

#include <string>
#include <string_view>

#include "motionsim/core/motion.h"

namespace motionsim {

enum class MotionFormat { kBvh, kFbx };

std::string_view motion_format_name(MotionFormat format);  // "bvh" / "fbx"

// By extension (case-insensitive); throws Error(kInvalidInput) for others.
MotionFormat motion_format_of(const std::string& path);

Motion load_motion(const std::string& path);

}  // namespace motionsim
