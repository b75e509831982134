#include "motionsim/jobs/request.h"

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

}  // namespace motionsim
