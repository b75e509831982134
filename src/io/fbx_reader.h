#pragma once
// In-memory entry points of the FBX reader (for the fuzz targets and tests).

#include <cstdint>
#include <span>
#include <string>

#include "io/fbx_scene.h"
#include "motionsim/core/motion.h"
#include "motionsim/io/fbx.h"

namespace motionsim::detail {

// Binary when `bytes` starts with the binary FBX magic, ASCII otherwise.
FbxScene read_fbx_scene_from_memory(std::span<const std::uint8_t> bytes, const std::string& path);

Motion read_fbx_memory(std::span<const std::uint8_t> bytes, const std::string& path,
                       const FbxReadOptions& options);

}  // namespace motionsim::detail
