#include "motionsim/jobs/request.h"

#include "motionsim/core/error.h"

namespace motionsim {

void throw_if_invalid(std::span<const RequestProblem> problems) {
  if (problems.empty()) return;
  std::string message;
  for (const RequestProblem& problem : problems)
    message += (message.empty() ? "" : "; ") + problem.message;
  throw Error(ErrorCode::kUsage, message);
}

}  // namespace motionsim
