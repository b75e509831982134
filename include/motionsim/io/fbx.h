#pragma once
// FBX reading through Assimp (binary and ASCII).
//
// Every joint is sampled at uniform frame times over the take's time span at
// the file's frame rate. A joint's rotation is its complete local rotation
// (pre-rotation included) and its translation the animated one.

#include <cstdint>
#include <span>
#include <string>

#include "motionsim/core/motion.h"

namespace motionsim {

// The Assimp import runs in a forked child process, so that a corrupted file
// that makes Assimp abort or crash becomes an Error instead of ending the
// caller's process. Calls are serialized by a process-wide lock. As with any
// fork of a multithreaded process, do not call it while other threads of the
// process are busy (allocating, holding locks): load files first, then start
// parallel work, as `motionsim evaluate` does.
Motion read_fbx_file(const std::string& path);
// The same from a file's bytes in memory; `path_for_errors` names it in messages.
Motion parse_fbx(std::span<const std::uint8_t> bytes, const std::string& path_for_errors);

}  // namespace motionsim
