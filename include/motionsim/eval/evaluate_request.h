#pragma once
// The evaluate job as one request: which takes (files and folders, their
// labels, the design), the evaluation's options and the UTW modes. The CLI,
// Python and the Dask path fill a request and call validate() and
// select_takes() / run_evaluation(): the checks, defaults and messages are
// here, once.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "motionsim/core/request_problem.h"
#include "motionsim/eval/evaluation.h"
#include "motionsim/eval/labels.h"
#include "motionsim/eval/takes.h"

namespace motionsim {

struct TakeSelection {
  std::vector<std::string> paths;    // BVH/FBX files and folders of them (not recursive)
  std::optional<std::string> group;  // regex on the file name giving the movement
  std::string labels;                // manifest CSV (labels.h); empty: movements from names
  std::string label_column = std::string(kDefaultLabelColumn);
  bool ignore_unlabelled = false;  // manifest mismatches as warnings, not errors
  int max_takes = 0;               // takes kept per movement (seeded choice); 0: every take

  std::vector<RequestProblem> validate() const;
};

struct EvaluateRequest {
  TakeSelection takes;
  EvaluationOptions options;
  // Each mode evaluated on the same alignments (evaluate_takes_each_utw).
  std::vector<UtwMode> utw_modes = {UtwMode::kSlerp};

  // Every problem of the request, in its own terms (field names), takes'
  // and options' alike; empty when valid.
  std::vector<RequestProblem> validate() const;
};

// "both" -> slerp and euler; "slerp" / "euler" -> one; nullopt otherwise.
std::optional<std::vector<UtwMode>> parse_utw_modes(const std::string& text);
// The request's UTW modes (and options.utw, the first) from their name, as
// every front end gives it: "slerp", "euler" or "both". Throws
// Error(kInvalidArgument) on the field "utw_modes" for another name.
void set_utw_modes(EvaluateRequest& request, const std::string& text);

// throw_if_invalid(request.validate()): Error(kInvalidArgument) listing
// every problem ("; " joined) when validate() finds any.
void check_request(const EvaluateRequest& request);

// The takes of a selection grouped into movements (collect_take_files, then
// group_selected_files). Throws as those do.
TakeGrouping select_takes(const TakeSelection& selection, std::uint64_t seed);
// Files already listed (sorted as collect_take_files sorts them; URLs too)
// grouped by the selection's labels or file names, then the design with
// `seed`.
TakeGrouping group_selected_files(const TakeSelection& selection,
                                  const std::vector<std::string>& files, std::uint64_t seed);

// check_request, select_takes and evaluate_takes_each_utw.
std::vector<EvaluationResult> run_evaluation(const EvaluateRequest& request,
                                             EvaluationProgress* progress = nullptr);

}  // namespace motionsim
