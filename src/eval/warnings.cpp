#include "motionsim/eval/warnings.h"

#include <algorithm>

namespace motionsim {

namespace {

constexpr std::size_t kNamesShown = 3;

}  // namespace

std::string EvaluationWarning::line() const {
  if (names.size() == 1) {
    const std::size_t slot = singular.find("{}");
    if (slot != std::string::npos)
      return singular.substr(0, slot) + names[0] + singular.substr(slot + 2);
  }
  std::string out = std::to_string(names.size()) + " " + (names.size() == 1 ? singular : plural);
  if (names.empty()) return out;
  out += ": ";
  const std::size_t shown = std::min(names.size(), kNamesShown);
  for (std::size_t i = 0; i < shown; ++i) out += (i > 0 ? ", " : "") + names[i];
  if (names.size() > shown) out += " and " + std::to_string(names.size() - shown) + " more";
  return out;
}

std::vector<std::string> warning_lines(const std::vector<EvaluationWarning>& warnings) {
  std::vector<std::string> lines;
  lines.reserve(warnings.size());
  for (const EvaluationWarning& warning : warnings) lines.push_back(warning.line());
  return lines;
}

void add_warning(std::vector<EvaluationWarning>& warnings, std::string_view kind,
                 std::string_view singular, std::string_view plural, std::string name) {
  auto it = std::find_if(warnings.begin(), warnings.end(),
                         [&](const EvaluationWarning& w) { return w.kind == kind; });
  if (it == warnings.end()) {
    warnings.push_back({std::string(kind), std::string(plural), std::string(singular), {}});
    it = warnings.end() - 1;
  }
  it->names.push_back(std::move(name));
}

}  // namespace motionsim
