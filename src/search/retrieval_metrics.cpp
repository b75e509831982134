// precision@k, recall@k and AP@k of one ranked list (definitions in the header).

#include "motionsim/search/retrieval_metrics.h"

#include <algorithm>
#include <string>

#include "motionsim/core/error.h"

namespace motionsim {

RetrievalScores retrieval_scores(std::span<const std::uint8_t> relevant, int relevant_total,
                                 int cutoff) {
  if (cutoff < 1)
    throw_invalid_argument("retrieval_scores: cutoff must be at least 1, got " +
                           std::to_string(cutoff));
  if (relevant_total < 1) {
    throw_invalid_argument("retrieval_scores: a query needs at least one relevant clip, got " +
                           std::to_string(relevant_total));
  }
  RetrievalScores out;
  double precision_sum = 0.0;
  const std::size_t n = std::min(relevant.size(), static_cast<std::size_t>(cutoff));
  for (std::size_t i = 0; i < n; ++i) {
    if (!relevant[i]) continue;
    ++out.hits;
    precision_sum += static_cast<double>(out.hits) / static_cast<double>(i + 1);
  }
  out.precision = static_cast<double>(out.hits) / cutoff;
  out.recall = static_cast<double>(out.hits) / relevant_total;
  out.average_precision = precision_sum / std::min(relevant_total, cutoff);
  return out;
}

}  // namespace motionsim
