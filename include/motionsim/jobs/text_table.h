#pragma once
// Columns for people, as the jobs' text output prints them.

#include <cstddef>
#include <string>
#include <vector>

namespace motionsim {

// `text` followed by spaces up to `width` characters (unchanged when longer).
std::string pad(const std::string& text, std::size_t width);

// Rows of cells as aligned columns: each column as wide as its widest cell
// (header included) plus `gap` spaces, the last column unpadded, one line per
// row. Column widths follow the data, so a long clip name never pushes the
// rest of its row out of line.
std::string text_table(const std::vector<std::vector<std::string>>& rows, std::size_t gap = 2);

}  // namespace motionsim
