#pragma once
// Finding takes that hold the same motion data (the BCU set has one such
// pair: All_Fours_02 and All_Fours_03), which would score as identical and
// bias an evaluation.
//
// "The same" is decided channel by channel with small absolute tolerances,
// not bitwise: a re-export of the same curves, or the same file read through
// a different chain of double-precision operations, differs by rounding
// (signed zeros, about 1e-15 degrees on a locked axis) and is still the same
// motion. The tolerances sit far above double rounding of the values a take
// holds (angles within a few turns, positions within 100 m: rounding below
// 1e-12 degrees and 1e-11 cm) and far below anything a capture or a float32
// key can express as a difference between two performances (a float32
// angle key near 1 degree has a resolution of 1.2e-7 degrees, a capture's
// noise is about 0.01 cm), so two different takes never meet them on every
// channel of every frame.

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "motionsim/core/motion.h"

namespace motionsim {

struct DuplicateTolerance {
  // Authored Euler channels (when both motions have them), degrees.
  double euler_deg = 1e-9;
  // Rotations: each component of the unit quaternions, the sign of one
  // quaternion chosen to match the other (q and -q are one rotation).
  // 1e-11 is a rotation angle of at most about 4e-11 rad (2.3e-9 degrees).
  double quaternion = 1e-11;
  // Local translations, centimetres.
  double translation_cm = 1e-9;
};

// Same frame count, joint count and Euler presence, and every channel of
// every frame within `tolerance` (absolute). A NaN never compares equal.
bool same_motion_data(const Motion& a, const Motion& b, const DuplicateTolerance& tolerance = {});

// A candidate key: equal for any two motions same_motion_data can accept (a
// hash of the frame count, joint count and Euler presence; the channels
// cannot be hashed under a tolerance). Motions with different keys are never
// duplicates.
std::uint64_t motion_data_hash(const Motion& motion);

// Index pairs (i < j) of equal hashes, in index order: the candidates that
// find_duplicate_motions confirms with same_motion_data (for motions hashed
// in different places, e.g. by the workers of a distributed evaluation).
std::vector<std::pair<int, int>> equal_hash_pairs(std::span<const std::uint64_t> hashes);

// Index pairs (i < j) of motions with the same data (same_motion_data), in
// index order. Only motions of equal keys (motion_data_hash) are compared.
std::vector<std::pair<int, int>> find_duplicate_motions(std::span<const Motion* const> motions,
                                                        const DuplicateTolerance& tolerance = {});

}  // namespace motionsim
