#pragma once
// Finding the takes of an evaluation and grouping them into movements
// (section 4.1 of the paper: each movement recorded three times).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motionsim {

// Expands files and folders into the motion files to evaluate: a folder
// contributes its .bvh and .fbx files (case-insensitive, not recursive); the
// list is sorted by file name (then by full path), duplicates removed. Throws
// Error(kInvalidInput) for a path that does not exist or is neither a file
// nor a folder, and for a named file that is not .bvh/.fbx.
std::vector<std::string> collect_take_files(const std::vector<std::string>& paths);

// A take's movement: the file name without extension and without a trailing
// take number `_?\d+_?` ("Walk_01.fbx" -> "Walk", "3_Jumps_02_.fbx" ->
// "3_Jumps"). A name that is only digits keeps its name.
std::string movement_of(std::string_view path);

// With `group_regex` (ECMAScript syntax, searched in the file name without
// extension): the first capture group, or the whole match without groups.
// Throws Error(kUsage) for a malformed regex and Error(kInvalidInput) naming
// the file when it does not match.
std::string movement_of(std::string_view path, const std::string& group_regex);

struct Movement {
  std::string name;
  std::vector<std::string> takes;  // exactly three, in name order
};

struct TakeGrouping {
  std::vector<Movement> movements;  // in order of first appearance (name order)
  std::vector<std::string> warnings;
};

// Groups files (already sorted) by movement. Movements with fewer than three
// takes are skipped with a warning; of more than three, the first three are
// kept, with a warning naming those left out.
TakeGrouping group_takes(const std::vector<std::string>& files,
                         const std::optional<std::string>& group_regex = {});

}  // namespace motionsim
