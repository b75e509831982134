#pragma once
// The paper's claims tested on an evaluation (eval/claims.h), as tables:
// per comparison the overlap and MAP differences with their 95% paired
// bootstrap intervals and a verdict, per claim the overall verdict.

#include <span>
#include <string>

#include "motionsim/eval/claims.h"
#include "motionsim/eval/evaluation.h"

namespace motionsim {

// Markdown: a heading line naming the UTW mode and the resamples, then one
// table with a bold row per claim (its verdict and counts) followed by a row
// per comparison "A vs B": overlap difference, MAP difference (each
// "+0.012 [+0.004, +0.020]", positive favouring A) and the verdict; then the
// rule that gives the verdicts.
std::string claims_markdown(const EvaluationResult& result);

// One row per claim, one verdict column per run (the UTW modes of
// `--utw both`), for a side-by-side glance. Runs must be of the same data.
std::string claims_summary_markdown(std::span<const EvaluationResult> runs);

// Display name of a claim side: a metric's label ("Displacement vector
// Kendall") or the mean's label ("Kendall mean").
std::string claim_side_label(const ClaimSide& side);

}  // namespace motionsim
