#pragma once
// Finding the takes of an evaluation and grouping them into movements
// (section 4.1 of the paper: each movement recorded three times; a library
// records a movement any number of times, see pair_sets.h).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motionsim/eval/pair_sets.h"
#include "motionsim/eval/warnings.h"

namespace motionsim {

// Expands files and folders into the motion files to evaluate: a folder
// contributes its .bvh and .fbx files (case-insensitive, not recursive); the
// list is sorted by file name (then by full path), duplicates removed. Throws
// Error(kNotFound) for a path that does not exist or a folder without takes,
// Error(kUnsupported) for one that is neither a file nor a folder and for a
// named file that is not .bvh/.fbx.
std::vector<std::string> collect_take_files(const std::vector<std::string>& paths);

// A take's movement: the file name without extension and without a trailing
// take number `_?\d+_?` ("Walk_01.fbx" -> "Walk", "3_Jumps_02_.fbx" ->
// "3_Jumps"). A name that is only digits keeps its name.
std::string movement_of(std::string_view path);

// With `group_regex` (ECMAScript syntax, searched in the file name without
// extension): the first capture group, or the whole match without groups.
// Throws Error(kInvalidArgument) for a malformed regex and Error(kCorruptInput) naming
// the file when it does not match.
std::string movement_of(std::string_view path, const std::string& group_regex);

struct SkippedTake {
  std::string file;
  std::string reason;  // "movement has fewer than three takes", "beyond max_takes (seeded choice)"
};

struct Movement {
  std::string name;
  // The takes used, in design order: name order when there are exactly
  // three, else a seeded shuffle of it (TakeDesign). movement_triplets gives
  // the triplets of this order.
  std::vector<std::string> takes;
  std::vector<SkippedTake> skipped;
};

// A movement's triplets for `take_count` takes in design order (indices
// into Movement::takes): takes 3i, 3i+1, 3i+2 for each full triplet, then
// the one or two left over completed with takes of the first triplets, so
// every take is in a triplet and, from seven takes on, no take pair appears
// in two triplets (with four, the pair (0, 1) does). None below three takes.
std::vector<std::array<int, kTakesPerTriplet>> movement_triplets(int take_count);

// How the takes of a movement become its design.
struct TakeDesign {
  // Takes kept per movement (a seeded choice, not name order); 0: every take.
  int max_takes = 0;
  // Seed of the shuffle of movements with more than three takes (each
  // movement's stream also depends on its name).
  std::uint64_t seed = 1;
};

struct TakeGrouping {
  std::vector<Movement> movements;          // three takes or more, in order of first appearance
  std::vector<Movement> skipped_movements;  // fewer than three takes: every take skipped
  std::vector<EvaluationWarning> warnings;
};

// Groups (file, movement) pairs, in that order, into movements: movements
// with fewer than three takes are skipped with a warning; of more than
// three, every take is used in a seeded order, at most design.max_takes of
// them (the rest skipped with a warning). Throws Error(kInvalidArgument) for a
// max_takes of 1 or 2 or below 0.
TakeGrouping group_named_takes(const std::vector<std::pair<std::string, std::string>>& takes,
                               const TakeDesign& design = {});

// group_named_takes on files (already sorted) with the movement from the
// file name (movement_of).
TakeGrouping group_takes(const std::vector<std::string>& files,
                         const std::optional<std::string>& group_regex = {},
                         const TakeDesign& design = {});

}  // namespace motionsim
