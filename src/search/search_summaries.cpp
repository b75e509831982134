#include "motionsim/search/search_summaries.h"

namespace motionsim {

// First version (index side): no auxiliary arrays. The search engine
// replaces this with the summaries its lower bounds read.
std::vector<NamedArray> search_summaries(const ClipView& /*clip*/) { return {}; }

std::string_view search_summaries_version() { return "none"; }

}  // namespace motionsim
