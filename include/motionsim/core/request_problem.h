#pragma once
// A problem a request's validate() finds, in the library's own terms (the
// request's field name and the value given, never a front end's flag), and
// the one way a run refuses an invalid request. Here in core so that every
// module's requests (eval's EvaluateRequest as well as jobs/) share it; the
// checks several job requests share are in jobs/request.h.

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace motionsim {

struct RequestProblem {
  std::string field;    // the request's field, e.g. "band"
  std::string message;  // one sentence naming the field and the value, e.g. "band must be ..."
};

// Throws Error(kInvalidArgument) whose message is every problem's message
// joined by "; " (nothing when there is none). With a single problem the
// Error's field() is that problem's field.
void throw_if_invalid(std::span<const RequestProblem> problems);

// The checks requests of several modules share, each adding its problem (if
// any) to `problems` under the field name the requests use.
// band: a Sakoe-Chiba band, a positive finite fraction of the longer clip.
void check_band(const std::optional<double>& band, std::vector<RequestProblem>& problems);
// threads: 0 (all cores) or more.
void check_threads(int threads, std::vector<RequestProblem>& problems);

}  // namespace motionsim
