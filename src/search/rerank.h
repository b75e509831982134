#pragma once
// The rerank stage's pieces that search_library calls (rerank.cpp).

#include <span>
#include <vector>

#include "motionsim/metrics/metric.h"
#include "motionsim/metrics/scoring_clip.h"
#include "motionsim/rotation/pose_track.h"
#include "motionsim/search/clip_features.h"
#include "motionsim/search/search.h"

namespace motionsim::detail {

// Throws Error(kIncompatible) when `metric` needs authored Euler angles that
// `clip` lacks.
void check_euler(const ClipView& clip, const Metric& metric);

// The correlation `metric` between the library clip aligned by `alignment`
// (first library frame per query frame) and the query.
// (`query_track`: clip_track(query)).
double correlation_of(const ClipView& library_clip, std::span<const int> alignment,
                      const PoseTrack& query_track, const Metric& metric);
// The same for several metrics at once: the aligned clip read in place
// (aligned_clip_track, no frame copied) and its intermediates computed once
// (one PairScorer), one score per metric. `query_scoring` (a ScoringClip of
// the same query_track and metrics, or null) gives the query's own
// intermediates instead of computing them again for each library clip; the
// scores are the same bit for bit.
std::vector<double> correlations_of(const ClipView& library_clip, std::span<const int> alignment,
                                    const PoseTrack& query_track, std::span<const Metric> metrics,
                                    const ScoringClip* query_scoring = nullptr);

// The rerank order of a shortlist whose matches all have a score: higher
// correlation first, NaN last, ties keep the given (distance) order.
void sort_by_rerank_score(std::vector<SearchMatch>& matches);

}  // namespace motionsim::detail
