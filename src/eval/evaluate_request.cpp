#include "motionsim/eval/evaluate_request.h"

#include "motionsim/core/error.h"

namespace motionsim {

std::vector<RequestProblem> TakeSelection::validate() const {
  std::vector<RequestProblem> problems;
  if (paths.empty()) problems.push_back({"paths", "paths holds no file or folder"});
  if (group && !labels.empty()) {
    problems.push_back({"group", "group and labels: give one (a file name pattern or a manifest)"});
  }
  if (group && group->empty())
    problems.push_back({"group", "group is an empty regular expression"});
  if (label_column.empty())
    problems.push_back({"label_column", "label_column is an empty column name"});
  if (max_takes < 0 || max_takes == 1 || max_takes == 2) {
    problems.push_back({"max_takes", "max_takes must be 0 (every take) or at least 3, got " +
                                         std::to_string(max_takes)});
  }
  return problems;
}

std::vector<RequestProblem> EvaluateRequest::validate() const {
  std::vector<RequestProblem> problems = takes.validate();
  for (RequestProblem& p : options.validate()) problems.push_back(std::move(p));
  if (utw_modes.empty()) problems.push_back({"utw_modes", "utw_modes holds no UTW mode"});
  for (std::size_t i = 0; i < utw_modes.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (utw_modes[i] == utw_modes[j]) {
        problems.push_back({"utw_modes", "utw_modes gives " +
                                             std::string(utw_mode_name(utw_modes[i])) + " twice"});
      }
    }
  }
  return problems;
}

std::optional<std::vector<UtwMode>> parse_utw_modes(const std::string& text) {
  if (text == "both") return std::vector<UtwMode>{UtwMode::kSlerp, UtwMode::kEuler};
  const std::optional<UtwMode> mode = parse_utw_mode(text);
  if (!mode) return std::nullopt;
  return std::vector<UtwMode>{*mode};
}

void set_utw_modes(EvaluateRequest& request, const std::string& text) {
  const std::optional<std::vector<UtwMode>> modes = parse_utw_modes(text);
  if (!modes) {
    throw Error(ErrorKind::kInvalidArgument,
                "unknown utw mode '" + text + "' (expected slerp, euler or both)", {}, 0,
                "utw_modes");
  }
  request.utw_modes = *modes;
  request.options.utw = modes->front();
}

void check_request(const EvaluateRequest& request) { throw_if_invalid(request.validate()); }

TakeGrouping select_takes(const TakeSelection& selection, std::uint64_t seed) {
  return group_selected_files(selection, collect_take_files(selection.paths), seed);
}

TakeGrouping group_selected_files(const TakeSelection& selection,
                                  const std::vector<std::string>& files, std::uint64_t seed) {
  const TakeDesign design{selection.max_takes, seed};
  if (selection.labels.empty()) return group_takes(files, selection.group, design);
  const LabelManifest manifest = load_label_manifest(selection.labels, selection.label_column);
  LabelledTakes labelled = label_takes(manifest, files, selection.ignore_unlabelled);
  TakeGrouping grouping = group_named_takes(labelled.takes, design);
  labelled.warnings.insert(labelled.warnings.end(), grouping.warnings.begin(),
                           grouping.warnings.end());
  grouping.warnings = std::move(labelled.warnings);
  return grouping;
}

std::vector<EvaluationResult> run_evaluation(const EvaluateRequest& request,
                                             EvaluationProgress* progress) {
  check_request(request);
  const TakeGrouping grouping = select_takes(request.takes, request.options.seed);
  return evaluate_takes_each_utw(grouping, request.options, request.utw_modes, progress);
}

}  // namespace motionsim
