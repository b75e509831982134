#pragma once
// A clip cut down to the joints a computation reads.

#include <span>
#include <vector>

#include "motionsim/core/motion.h"

namespace motionsim {

// The clip with only `joints`, their ancestors and the root, in their
// original order, with their names, rest data, channels and every frame's
// values unchanged: forward kinematics, warps and every metric on those
// joints give the same numbers, bit for bit, on less data. `out_old_index`,
// when given, receives each kept joint's index in `motion`. Throws
// Error(kInvalidArgument) for a joint index out of range.
Motion keep_joint_chains(const Motion& motion, std::span<const int> joints,
                         std::vector<int>* out_old_index = nullptr);

}  // namespace motionsim
