#include "motionsim/jobs/request.h"

#include <cmath>
#include <sstream>

#include "motionsim/core/error.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim {

void throw_if_invalid(std::span<const RequestProblem> problems) {
  if (problems.empty()) return;
  std::string message;
  for (const RequestProblem& problem : problems)
    message += (message.empty() ? "" : "; ") + problem.message;
  throw Error(ErrorCode::kUsage, message);
}

void check_band(const std::optional<double>& band, std::vector<RequestProblem>& problems) {
  if (band && !(*band > 0.0 && std::isfinite(*band))) {
    std::ostringstream value;
    value << *band;
    problems.push_back(
        {"band", "band must be a positive fraction of the longer clip, got " + value.str()});
  }
}

void check_utw(const std::string& utw, std::vector<RequestProblem>& problems) {
  if (!parse_utw_mode(utw))
    problems.push_back({"utw", "unknown utw mode '" + utw + "' (expected slerp or euler)"});
}

void check_dtw_cost(const std::string& field, const std::string& value,
                    std::vector<RequestProblem>& problems) {
  if (!parse_dtw_cost(value)) {
    problems.push_back(
        {field, "unknown " + field + " '" + value + "' (expected angular or position)"});
  }
}

void check_threads(int threads, std::vector<RequestProblem>& problems) {
  if (threads < 0) {
    problems.push_back(
        {"threads", "threads must be 0 (all cores) or more, got " + std::to_string(threads)});
  }
}

}  // namespace motionsim
