#pragma once
// What every job request shares (include/motionsim/jobs/*.h): the problems
// its validate() finds, in the library's own terms (the request's field
// names and the values given, never a front end's flag names), and the one
// way a run refuses an invalid request.
//
// A front end translates its arguments into a request, may call validate()
// to word the problems in its own terms (the CLI prefixes its flag), and
// then runs the job; the run validates again and throws Error(kUsage)
// listing every problem, so a library caller meets the same checks.

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace motionsim {

struct RequestProblem {
  std::string field;    // the request's field, e.g. "band"
  std::string message;  // one sentence naming the field and the value, e.g. "band must be ..."
};

// Throws Error(kUsage) whose message is every problem's message joined by
// "; " (nothing when there is none).
void throw_if_invalid(std::span<const RequestProblem> problems);

// The checks several requests share, each adding its problem (if any) to
// `problems` under the field name the requests use.
// band: a Sakoe-Chiba band, a positive finite fraction of the longer clip.
void check_band(const std::optional<double>& band, std::vector<RequestProblem>& problems);
// utw: a uniform time warping mode, slerp or euler.
void check_utw(const std::string& utw, std::vector<RequestProblem>& problems);
// A DTW cost (angular or position) in the field `field` ("by" for search,
// "cost" for align).
void check_dtw_cost(const std::string& field, const std::string& value,
                    std::vector<RequestProblem>& problems);
// threads: 0 (all cores) or more.
void check_threads(int threads, std::vector<RequestProblem>& problems);

}  // namespace motionsim
