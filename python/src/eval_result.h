#pragma once
// The evaluation result as Python holds it, shared by eval.cpp (the run)
// and report.cpp (its tables and files).

#include <memory>
#include <string>
#include <vector>

#include "motionsim/eval/evaluation.h"

namespace motionsim::python {

struct PyEvaluation {
  // One run per UTW mode asked for (utw="both": slerp, then euler), as
  // evaluate_takes_each_utw returns them.
  std::shared_ptr<const std::vector<EvaluationResult>> runs;
  EvaluationOptions options;  // what the run was asked (the report's viewer pages redo some of it)
  std::vector<std::string> inputs;  // the paths given, which the report refuses to overwrite
  const EvaluationResult& first() const { return runs->front(); }
};

}  // namespace motionsim::python
