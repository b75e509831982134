#include "motionsim/jobs/request.h"

#include <algorithm>

#include "motionsim/core/error.h"
#include "motionsim/warp/dynamic_time_warp.h"
#include "motionsim/warp/uniform_time_warp.h"

namespace motionsim {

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

void check_shortlist(const std::optional<int>& shortlist, int k,
                     std::vector<RequestProblem>& problems) {
  const int least = std::max(k, 1);  // an invalid k has its own problem
  if (shortlist && *shortlist < least) {
    problems.push_back({"shortlist", "shortlist must be at least k (" + std::to_string(least) +
                                         "), got " + std::to_string(*shortlist)});
  }
}

}  // namespace motionsim
