#include "motionsim/core/request_problem.h"

#include <cmath>
#include <sstream>

#include "motionsim/core/error.h"

namespace motionsim {

void throw_if_invalid(std::span<const RequestProblem> problems) {
  if (problems.empty()) return;
  std::string message;
  for (const RequestProblem& problem : problems)
    message += (message.empty() ? "" : "; ") + problem.message;
  throw Error(ErrorKind::kInvalidArgument, message, {}, 0,
              problems.size() == 1 ? problems.front().field : std::string());
}

void check_band(const std::optional<double>& band, std::vector<RequestProblem>& problems) {
  if (band && !(*band > 0.0 && std::isfinite(*band))) {
    std::ostringstream value;
    value << *band;
    problems.push_back(
        {"band", "band must be a positive fraction of the longer clip, got " + value.str()});
  }
}

void check_threads(int threads, std::vector<RequestProblem>& problems) {
  if (threads < 0) {
    problems.push_back(
        {"threads", "threads must be 0 (all cores) or more, got " + std::to_string(threads)});
  }
}

}  // namespace motionsim
