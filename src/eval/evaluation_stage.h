#pragma once
// A timed stage of the evaluation, reported to an optional progress display
// and recorded (name, wall seconds) when it ends.

#include <chrono>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motionsim/eval/evaluation.h"

namespace motionsim::detail {

class EvaluationStage {
 public:
  EvaluationStage(EvaluationProgress* progress, std::string_view name, long total,
                  std::vector<std::pair<std::string, double>>& record)
      : progress_(progress),
        name_(name),
        record_(record),
        start_(std::chrono::steady_clock::now()) {
    if (progress_) progress_->begin(name, total);
  }
  ~EvaluationStage() {
    if (progress_) progress_->end();
    record_.emplace_back(
        name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  EvaluationStage(const EvaluationStage&) = delete;
  EvaluationStage& operator=(const EvaluationStage&) = delete;
  void advance() {
    if (progress_) progress_->advance(1);
  }

 private:
  EvaluationProgress* progress_;
  std::string name_;
  std::vector<std::pair<std::string, double>>& record_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace motionsim::detail
