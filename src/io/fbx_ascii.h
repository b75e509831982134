#pragma once
// ASCII FBX 7.x text into the record tree that binary files give
// (fbx_validate.h), so that one object-graph reader serves both.
//
// Grammar (as FBX writes it):
//   record   := NAME ':' [property {',' property}] ['{' record* '}']
//   property := "quoted string" | number | bare word | '*' COUNT '{' 'a' ':' numbers '}'
// A property list ends at the end of its line unless the line ends with ','.
// ';' starts a comment. `*N { a: ... }` is an array: its values become one
// array property (type 'd', encoding kInlineArray) of the record. Strings
// become type 'S', integers 'L', other numbers 'D', bare words 'S'.
//
// Iterative (no recursion), O(file size); a value count or nesting the text
// does not hold is refused with the line number. Files older than FBX 7
// (FBXHeaderExtension/FBXVersion below 7000) are refused.

#include <cstdint>
#include <span>
#include <string>

#include "io/fbx_validate.h"

namespace motionsim::detail {

// Throws Error(kCorruptInput) naming `path` and the line on malformed text.
FbxDocument parse_ascii_fbx(std::span<const std::uint8_t> text, const std::string& path);

}  // namespace motionsim::detail
