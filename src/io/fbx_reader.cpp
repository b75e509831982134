// FBX reading: file -> record tree (fbx_validate / fbx_ascii) -> object
// graph (fbx_scene) -> Motion (fbx_motion_builder, with fbx_curve and
// fbx_transform).

#include "io/fbx_reader.h"

#include <exception>
#include <new>

#include "io/fbx_ascii.h"
#include "io/fbx_motion_builder.h"
#include "io/fbx_scene.h"
#include "io/fbx_validate.h"
#include "motionsim/core/error.h"
#include "motionsim/io/fbx.h"

namespace motionsim {
namespace detail {

FbxScene read_fbx_scene_from_memory(std::span<const std::uint8_t> bytes, const std::string& path) {
  if (is_binary_fbx(bytes)) return read_fbx_scene(parse_binary_fbx(bytes, path), bytes, path);
  return read_fbx_scene(parse_ascii_fbx(bytes, path), bytes, path);
}

Motion read_fbx_memory(std::span<const std::uint8_t> bytes, const std::string& path,
                       const FbxReadOptions& options) {
  try {
    FbxScene scene = read_fbx_scene_from_memory(bytes, path);
    return build_fbx_motion(scene, find_fbx_stack(scene, options.take, path), path);
  } catch (const std::bad_alloc&) {
    throw_resource_limit(path, "FBX file too large to read into memory");
  }
}

}  // namespace detail

Motion read_fbx_file(const std::string& path, const FbxReadOptions& options) {
  const std::vector<std::uint8_t> bytes = detail::read_fbx_bytes(path);
  return detail::read_fbx_memory(bytes, path, options);
}

std::vector<TakeInfo> read_fbx_takes(const std::string& path) {
  const std::vector<std::uint8_t> bytes = detail::read_fbx_bytes(path);
  detail::FbxScene scene = detail::read_fbx_scene_from_memory(bytes, path);
  return detail::fbx_takes(scene, path);
}

Motion parse_fbx(std::span<const std::uint8_t> bytes, const std::string& path,
                 const FbxReadOptions& options) {
  if (bytes.size() > static_cast<std::size_t>(detail::kMaxFbxFileBytes)) {
    throw_resource_limit(path, "FBX file larger than 1 GiB");
  }
  return detail::read_fbx_memory(bytes, path, options);
}

}  // namespace motionsim
