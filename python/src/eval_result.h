#pragma once
// The evaluation result as Python holds it, shared by eval.cpp (the run)
// and report.cpp (its tables and files).

#include <memory>
#include <string>
#include <vector>

#include "motionsim/eval/evaluation.h"

namespace motionsim::python {

struct PyEvaluation {
  std::shared_ptr<const EvaluationResult> result;
  std::vector<std::string> inputs;  // the paths given, for the report's refusal to overwrite them
};

}  // namespace motionsim::python
