#pragma once
// Warnings of an evaluation, grouped by kind: a library of thousands of
// takes gives one line per kind (a count and the first three names), and
// the full list goes to the JSON document.

#include <string>
#include <string_view>
#include <vector>

namespace motionsim {

struct EvaluationWarning {
  std::string kind;  // stable key: "short-movement", "max-takes", "unlisted-input", ...
  // What happened to the named things, plural ("movements have fewer than
  // three takes: skipped"), or singular when there is one name. A singular
  // holding "{}" is the whole line with the name in its place.
  std::string plural;
  std::string singular;
  std::vector<std::string> names;  // every one, in the order met

  // "3 movements have fewer than three takes: skipped: A, B, C" or, past
  // three names, "...: A, B, C and 4 more"; with one name "1 movement has
  // ...: A" (or the singular template filled).
  std::string line() const;
};

// The warnings' lines, in order.
std::vector<std::string> warning_lines(const std::vector<EvaluationWarning>& warnings);

// Appends `name` to the warning of `kind` in `warnings` (created with the
// given texts at the end when absent).
void add_warning(std::vector<EvaluationWarning>& warnings, std::string_view kind,
                 std::string_view singular, std::string_view plural, std::string name);

}  // namespace motionsim
