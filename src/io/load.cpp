#include "motionsim/io/load.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "motionsim/core/error.h"
#include "motionsim/io/bvh.h"
#include "motionsim/io/fbx.h"

namespace motionsim {
namespace {

void check_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw_not_found(path, "no such file");
  if (std::filesystem::is_directory(path, ec))
    throw_unsupported(path, "is a directory, not a motion file");
}

}  // namespace

std::string_view motion_format_name(MotionFormat format) {
  return format == MotionFormat::kBvh ? "bvh" : "fbx";
}

MotionFormat motion_format_of(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".bvh") return MotionFormat::kBvh;
  if (extension == ".fbx") return MotionFormat::kFbx;
  throw_unsupported(path, "unsupported file type '" + extension + "' (expected .bvh or .fbx)");
}

Motion load_motion(const std::string& path) { return load_motion(path, LoadOptions{}); }

Motion load_motion(const std::string& path, const LoadOptions& options) {
  const MotionFormat format = motion_format_of(path);
  check_file(path);
  if (format == MotionFormat::kBvh) {
    if (!options.take.empty())
      throw_not_found(path, "BVH files have no takes (take '" + options.take + "' asked for)");
    return read_bvh_file(path);
  }
  return read_fbx_file(path, FbxReadOptions{options.take});
}

std::vector<TakeInfo> list_takes(const std::string& path) {
  const MotionFormat format = motion_format_of(path);
  check_file(path);
  if (format == MotionFormat::kBvh) return {};
  return read_fbx_takes(path);
}

Motion load_motion_from_bytes(std::span<const std::uint8_t> bytes, const std::string& name,
                              const LoadOptions& options) {
  const MotionFormat format = motion_format_of(name);
  if (format == MotionFormat::kBvh) {
    if (!options.take.empty())
      throw_not_found(name, "BVH files have no takes (take '" + options.take + "' asked for)");
    return parse_bvh(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                     name);
  }
  return parse_fbx(bytes, name, FbxReadOptions{options.take});
}

}  // namespace motionsim
