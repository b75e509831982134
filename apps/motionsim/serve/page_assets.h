#pragma once
// The library page's files (web/library/), compiled into the executable at
// build time (apps/motionsim/CMakeLists.txt runs cmake/embed_files.cmake).

#include <span>
#include <string_view>

namespace motionsim::cli::serve::page {

struct WebAsset {
  std::string_view name;  // file name, e.g. "main.js"
  std::string_view content;
};

std::span<const WebAsset> web_assets();

}  // namespace motionsim::cli::serve::page
