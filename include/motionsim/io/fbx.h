#pragma once
// FBX reading (binary FBX 7.1-7.7 and ASCII FBX 7.x), by the project's own
// reader: the record tree, the object graph, the authored animation curves
// and the FBX node transform (see docs/fbx.md).
//
// A take (AnimationStack) is sampled at every frame of its declared span at
// the file's frame rate. Euler channels are the authored Lcl Rotation curve
// values (exact at keys, the curve's own interpolation between them); a
// joint's rotation is its complete local rotation (pre-rotation, animated
// rotation, inverse post-rotation) and its translation the animated one with
// pivots, offsets and ancestors' scale applied. Positions are in
// centimetres. Thread-safe: files may be read in parallel.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "motionsim/core/motion.h"

namespace motionsim {

struct FbxReadOptions {
  // AnimationStack to read, by name; empty: the file's first.
  std::string take;
};

// One take of a file: its name and declared span.
struct TakeInfo {
  std::string name;
  double start_s = 0.0;
  double stop_s = 0.0;
  int frames = 0;  // at the file's frame rate, both ends included
};

// Throws Error naming `path`: kNotFound for a file that cannot be opened or
// a take it does not have, kCorruptInput for a corrupted file, kUnsupported
// for an FBX version or rotation order it does not read, kResourceLimit
// for a file over 1 GiB or more skeleton nodes than it holds.
Motion read_fbx_file(const std::string& path, const FbxReadOptions& options = {});

// The file's takes, in file order.
std::vector<TakeInfo> read_fbx_takes(const std::string& path);
// The same from a file's bytes in memory; `path_for_errors` names it in messages.
Motion parse_fbx(std::span<const std::uint8_t> bytes, const std::string& path_for_errors,
                 const FbxReadOptions& options = {});

}  // namespace motionsim
