#pragma once
// The rerank stage's pieces that search_library calls (rerank.cpp).

#include <span>

#include "motionsim/core/motion.h"
#include "motionsim/metrics/metric.h"
#include "motionsim/search/clip_features.h"

namespace motionsim::detail {

// Throws Error(kIncompatible) when `metric` needs authored Euler angles that
// `clip` lacks.
void check_euler(const ClipView& clip, const Metric& metric);

// The correlation `metric` between the library clip aligned by `alignment`
// (first library frame per query frame) and the query.
double correlation_of(const ClipView& library_clip, std::span<const int> alignment,
                      const Motion& query_motion, const ClipView& query, const Metric& metric);

}  // namespace motionsim::detail
