#pragma once
// The browser viewer: one self-contained HTML file showing a pair of clips
// (ViewerData) in 3-D with playback, the per-joint distance curves, the DTW
// cost matrix with its path and the metrics' scores.
//
// Self-contained: styles, data and script are inline (the script's ES
// modules as data: URLs behind an import map), nothing is fetched when the
// page is opened. The page's sources are web/viewer/, compiled into the
// library at build time. docs/viewer.md describes the page and its data.

#include <string>
#include <string_view>

#include "motionsim/view/viewer_data.h"

namespace motionsim {

// The data block embedded in the page, as JSON (see docs/viewer.md):
// arrays of numbers as base64 of little-endian Float32 / Int32 / Uint8.
std::string viewer_data_json(const ViewerData& data);

// One clip of that block ("a" or "b"), on its own (`motionsim serve`'s
// GET /api/clips/{id}/motion).
std::string viewer_clip_json(const ViewerClip& clip);

// The whole page. `title` defaults to "A vs B".
std::string viewer_html(const ViewerData& data, std::string_view title = {});

// Standard base64 (RFC 4648, with padding) of `bytes`.
std::string base64_encode(std::string_view bytes);

}  // namespace motionsim
