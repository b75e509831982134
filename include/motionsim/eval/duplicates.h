#pragma once
// Finding takes that hold identical motion data (the BCU set has one such
// pair: All_Fours_02 and All_Fours_03), which would score as identical and
// bias an evaluation.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "motionsim/core/motion.h"

namespace motionsim {

// A hash of the frame count, joint count and the bytes of the rotation and
// translation buffers.
std::uint64_t motion_data_hash(const Motion& motion);

// Exact comparison of frame count, joint count, rotation and translation
// buffers (bitwise: a copy compares equal, a re-export usually does not).
bool same_motion_data(const Motion& a, const Motion& b);

// Index pairs (i < j) of equal hashes, in index order: the candidates that
// find_duplicate_motions confirms with same_motion_data (for motions hashed
// in different places, e.g. by the workers of a distributed evaluation).
std::vector<std::pair<int, int>> equal_hash_pairs(std::span<const std::uint64_t> hashes);

// Index pairs (i < j) of motions with identical data, in index order.
// Hashes first, exact comparison only on equal hashes.
std::vector<std::pair<int, int>> find_duplicate_motions(std::span<const Motion* const> motions);

}  // namespace motionsim
