#pragma once
// A self-contained HTML page of an evaluation: inline CSS and inline SVG
// plots drawn here, no scripts, no fonts or anything else from the network.

#include <span>
#include <string>
#include <vector>

#include "motionsim/eval/evaluation.h"
#include "motionsim/report/viewer_pages.h"

namespace motionsim {

// `viewer_pages` (write_viewer_pages) are linked in a section of their own.
std::string html_report(const EvaluationResult& result,
                        const std::vector<ViewerPageLink>& viewer_pages = {});
// Several runs of one data set under different UTW modes (`--utw both`):
// Table 1 and the normality tests per mode, the claims side by side, the
// timing of the first run, and score histograms per mode only for the
// metrics whose scores differ between the modes.
std::string html_report(std::span<const EvaluationResult> runs,
                        const std::vector<ViewerPageLink>& viewer_pages = {});

// Writes table1.md (evaluation_markdown), table1.json (evaluation_json),
// scores.csv and report.html into `dir` (created if missing), each
// atomically. With several runs the scores go to scores-<mode>.csv, one file
// per UTW mode, and there is no scores.csv. Throws Error(kInvalidArgument) when `dir`
// is one of `inputs` or an input file, and Error(kOutputNotWritable) when it cannot be
// written.
void write_report_dir(const EvaluationResult& result, const std::string& dir,
                      const std::vector<std::string>& inputs,
                      const std::vector<ViewerPageLink>& viewer_pages = {});
void write_report_dir(std::span<const EvaluationResult> runs, const std::string& dir,
                      const std::vector<std::string>& inputs,
                      const std::vector<ViewerPageLink>& viewer_pages = {});

}  // namespace motionsim
