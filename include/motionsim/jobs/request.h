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

}  // namespace motionsim
