#pragma once
// Text inside the project's HTML pages (the viewer, the evaluation and
// retrieval reports).

#include <string>
#include <string_view>

namespace motionsim {

// `text` with &, <, >, " and ' escaped: safe in element text and in quoted
// attribute values of either quote.
std::string html_escape(std::string_view text);

}  // namespace motionsim
