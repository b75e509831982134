#pragma once
// A self-contained HTML page of an evaluation: inline CSS and inline SVG
// plots drawn here, no scripts, no fonts or anything else from the network.

#include <string>
#include <vector>

#include "motionsim/eval/evaluation.h"
#include "motionsim/report/viewer_pages.h"

namespace motionsim {

// `viewer_pages` (write_viewer_pages) are linked in a section of their own.
std::string html_report(const EvaluationResult& result, const std::vector<ViewerPageLink>& viewer_pages = {});

// Writes table1.md, table1.json, scores.csv and report.html into `dir`
// (created if missing), each atomically. Throws Error(kUsage) when `dir` is
// one of `inputs` or an input file, and Error(kOutput) when it cannot be
// written.
void write_report_dir(const EvaluationResult& result, const std::string& dir, const std::vector<std::string>& inputs,
                      const std::vector<ViewerPageLink>& viewer_pages = {});

}  // namespace motionsim
