#pragma once
// The files of web/viewer/, compiled into the library at build time
// (cmake/web_assets.cmake generates the definition of web_assets()).

#include <span>
#include <string_view>

namespace motionsim::detail {

struct WebAsset {
  std::string_view name;  // file name, e.g. "main.js"
  std::string_view content;
};

std::span<const WebAsset> web_assets();

// The asset of that name; throws std::logic_error when it is missing (a
// build error, not bad input).
std::string_view web_asset(std::string_view name);

}  // namespace motionsim::detail
