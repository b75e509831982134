#pragma once
// What a loader needs from an FBX file that Assimp does not expose: each
// model's Euler rotation order (Assimp keeps only quaternions) and the take's
// declared time span, read straight from the file's own records.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>

#include "io/fbx_validate.h"

namespace motionsim::detail {

struct FbxModelFacts {
  std::string type;          // "LimbNode", "Null", "Mesh", ...
  int rotation_order = 0;    // FBX enum, eEulerXYZ = 0 when the file does not say
  // The static (default) Lcl Rotation, authored Euler angles in degrees: picks
  // the branch of the first frame's Euler decomposition.
  std::optional<std::array<double, 3>> lcl_rotation_deg;
};

struct FbxFileFacts {
  std::map<std::string, FbxModelFacts> models;  // by model name (as Assimp names nodes)
  // The current take's LocalTime (FBX ticks), when the file has a Takes section.
  std::optional<std::int64_t> take_start;
  std::optional<std::int64_t> take_stop;
};

// From a validated binary record tree.
FbxFileFacts binary_fbx_facts(const FbxDocument& document);

// From ASCII FBX text (a line scan of Model blocks and the Takes section;
// anything it does not recognise is left at its default).
FbxFileFacts ascii_fbx_facts(std::span<const std::uint8_t> text);

}  // namespace motionsim::detail
