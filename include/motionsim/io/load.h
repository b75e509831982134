#pragma once
// Loading a motion file of any supported format, chosen by extension.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "motionsim/core/motion.h"
#include "motionsim/io/fbx.h"

namespace motionsim {

enum class MotionFormat { kBvh, kFbx };

std::string_view motion_format_name(MotionFormat format);  // "bvh" / "fbx"

// By extension (case-insensitive); throws Error(kUnsupported) for others.
MotionFormat motion_format_of(const std::string& path);

struct LoadOptions {
  // FBX: the take (AnimationStack) to load by name; empty: the first.
  // BVH files have no takes: a non-empty name is an error.
  std::string take;
};

// Thread-safe: several files may be loaded in parallel.
Motion load_motion(const std::string& path);
Motion load_motion(const std::string& path, const LoadOptions& options);

// The takes of a file (FBX: its AnimationStacks; BVH: none).
std::vector<TakeInfo> list_takes(const std::string& path);

// The same from the bytes of a file held in memory (a file shipped to where
// it cannot be read, e.g. a cluster worker): the format by the extension of
// `name`, which names the file in error messages as `path` does above.
Motion load_motion_from_bytes(std::span<const std::uint8_t> bytes, const std::string& name,
                              const LoadOptions& options = {});

}  // namespace motionsim
