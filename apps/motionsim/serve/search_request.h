#pragma once
// The API's JSON search options translated into the library's
// SearchRequest (motionsim/jobs/search_job.h), whose validate() is the one
// check of their values; here only the JSON's shape is checked (known
// fields, their JSON types) and the server's own limits.
//
// Body: {"clip": ID, "k": 10, "by": "angular", "band": 0.1, "rerank": null,
// "shortlist": null, "subsequence": false}; every field but "clip" may be
// left out (the request's defaults) or null where the option is optional.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "motionsim/jobs/search_job.h"
#include "motionsim/jobs/view_job.h"

namespace motionsim::cli::serve {

// The server's limits on what one request may ask (not the options'
// validity: memory and time per request).
inline constexpr int kMaxK = 1000;
inline constexpr int kMaxShortlist = 10000;

// `text` parsed as a JSON object; HttpError 400 otherwise.
nlohmann::json parse_json_object(std::string_view text);

struct ApiSearch {
  std::optional<std::size_t> clip;  // the query clip's id, when given
  SearchRequest request;
};

// HttpError 400 listing every problem (shape, then the request's own
// validate(), then the server's limits). `clip_allowed`: the JSON body's
// form (a multipart `options` part must not name a clip).
ApiSearch api_search(const nlohmann::json& body, bool clip_allowed, std::size_t clip_count);

// The view job's request for a result beside its query: the search's
// "band" (the other search fields are accepted and ignored, so the page can
// send its search's options); HttpError 400 listing the problems of
// ViewRequest::validate().
ViewRequest view_request(const nlohmann::json& body);

}  // namespace motionsim::cli::serve
