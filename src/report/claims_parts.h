#pragma once
// Pieces of the claims tables shared by the JSON and HTML reports.

#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "motionsim/eval/claims.h"
#include "motionsim/eval/evaluation.h"
#include "motionsim/view/html_text.h"

namespace motionsim::detail {

// The "claims" array of the JSON document (see docs/evaluation.md).
nlohmann::json claims_json(std::span<const ClaimResult> claims);

// The report's claims section: a summary table (claim x run) and the
// comparisons with every run's differences side by side.
std::string claims_html(std::span<const EvaluationResult> runs);

}  // namespace motionsim::detail
