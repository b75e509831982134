#pragma once
// Viewer pages for an evaluation report: the pairs a reader would want to
// watch, chosen per pair set, written as `motionsim view` pages beside the
// report and linked from it.
//
// Per pair set (aligned, non-aligned, similar, dissimilar), with "the best
// metric" the one of lowest overlap (then highest MAP) for the set's
// comparison (alignment for aligned / non-aligned, similarity for the others):
//  - best:     the pair that metric scores most similar;
//  - worst:    the pair it scores least similar;
//  - disagree: the pair on which it and a second metric disagree most: the
//              best metric of the other kind (distance for a correlation and
//              the reverse; the second best when only one kind was
//              evaluated), by the largest difference of the pair's rank
//              fractions (0 least, 1 most similar, ties at their mean rank).
// A set's pages are distinct pairs; a set of one pair gets one page.

#include <string>
#include <vector>

#include "motionsim/eval/evaluation.h"

namespace motionsim {

struct ViewerPageLink {
  PairSet set = PairSet::kAligned;
  std::string kind;  // "best", "worst", "disagree"
  int pair = 0;      // index into EvaluationResult::sets.pairs
  int member = 0;    // index into the set's members (and MetricResult::scores)
  // The metrics behind the choice and the pair's scores by them (as the
  // tests used them: distances normalised); `second_*` only for "disagree".
  std::string metric;
  double score = 0.0;
  std::string second_metric;
  double second_score = 0.0;
  std::string file;  // relative to the report folder, e.g. "viewers/aligned-best.html"
};

// Deterministic: depends on the scores only.
std::vector<ViewerPageLink> choose_viewer_pairs(const EvaluationResult& result);

// Loads the takes the chosen pairs need (with the evaluation's options:
// joints, DTW band, UTW mode), rebuilds their clips as the evaluation did
// (aligned clips by DTW) and writes one page per pair into `dir`/viewers/,
// atomically. Throws Error(kOutputNotWritable) when the folder cannot be written and
// Error(kInvalidArgument) when a page would overwrite one of `inputs` or the takes.
std::vector<ViewerPageLink> write_viewer_pages(const EvaluationResult& result,
                                               const EvaluationOptions& options,
                                               const std::string& dir,
                                               const std::vector<std::string>& inputs);

// The report's section: a table of the pages with why each was chosen.
// Empty string for no pages.
std::string viewer_pages_html(const EvaluationResult& result,
                              const std::vector<ViewerPageLink>& pages);

}  // namespace motionsim
