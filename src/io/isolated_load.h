#pragma once
// Running a loader in a child process.
//
// Assimp 5.2 as Debian ships it keeps its assertions and recurses without
// bound on some malformed FBX files (fuzzing found an ai_assert abort and a
// stack overflow). No validation of ours can rule out every such path inside
// a library we do not own, so the FBX import runs in a forked child: whatever
// happens there, the caller gets either the Motion or an Error naming the
// file, never a crash or a hang.

#include <chrono>
#include <functional>
#include <string>

#include "motionsim/core/motion.h"

namespace motionsim::detail {

// Forks, runs `load` in the child and returns its result to the parent
// through a pipe. An Error thrown in the child is rethrown in the parent; a
// child killed by a signal, or still running after `timeout`, becomes
// Error(kInvalidInput) naming `path`.
Motion load_in_child_process(const std::string& path, const std::function<Motion()>& load,
                             std::chrono::milliseconds timeout);

}  // namespace motionsim::detail
