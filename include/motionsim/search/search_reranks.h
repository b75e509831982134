#pragma once
// The two-stage ranking (search.h, the paper's section 6) by several
// correlation metrics at once, for the retrieval benchmark (`motionsim index
// evaluate`): the distance stage's shortlist is found ONCE by
// search_library's engine, each shortlisted clip is aligned once and scored
// by every metric from one PairScorer, and each metric's list is ordered
// exactly as search_library orders a rerank (higher first, NaN last, ties
// by distance rank) and cut to k. For every metric m the result equals
// search_library with options.rerank = m.

#include <span>
#include <vector>

#include "motionsim/metrics/metric.h"
#include "motionsim/search/search.h"

namespace motionsim {

struct RerankedSearch {
  // The distance stage: the shortlist_size(options) nearest clips in
  // distance order, no score (its first k are search_library's result
  // without a rerank).
  std::vector<SearchMatch> shortlist;
  // Per metric (in the order given): its first k of the shortlist, scored.
  std::vector<std::vector<SearchMatch>> reranked;
  SearchStats stats;  // of the distance stage; seconds: the whole call
};

// Clip mode only; options.rerank must be empty (the metrics are given
// here) and every metric a correlation (Error(kInvalidArgument) otherwise); throws as
// search_library does, and Error(kIncompatible) when a metric needs Euler
// angles that the query or a shortlisted clip lacks.
RerankedSearch search_library_reranks(const ClipView& query, const SearchLibrary& library,
                                      const SearchOptions& options,
                                      std::span<const Metric> metrics);

}  // namespace motionsim
