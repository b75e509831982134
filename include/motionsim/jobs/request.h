#pragma once
// What every job request shares (include/motionsim/jobs/*.h): the problems
// its validate() finds, in the library's own terms (the request's field
// names and the values given, never a front end's flag names), and the one
// way a run refuses an invalid request.
//
// A front end translates its arguments into a request, may call validate()
// to word the problems in its own terms (the CLI prefixes its flag), and
// then runs the job; the run validates again and throws Error(kInvalidArgument)
// listing every problem (throw_if_invalid, core/request_problem.h), so a
// library caller meets the same checks.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "motionsim/core/request_problem.h"

namespace motionsim {

// The checks several requests share, each adding its problem (if any) to
// `problems` under the field name the requests use (check_band and
// check_threads, which eval's requests share too, are in core/request_problem.h).
// utw: a uniform time warping mode, slerp or euler.
void check_utw(const std::string& utw, std::vector<RequestProblem>& problems);
// A DTW cost (angular or position) in the field `field` ("by" for search,
// "cost" for align).
void check_dtw_cost(const std::string& field, const std::string& value,
                    std::vector<RequestProblem>& problems);
// A rerank shortlist, when given, at least k: a shortlist shorter than the
// list asked for could not fill it (search and index evaluate alike).
void check_shortlist(const std::optional<int>& shortlist, int k,
                     std::vector<RequestProblem>& problems);

}  // namespace motionsim
