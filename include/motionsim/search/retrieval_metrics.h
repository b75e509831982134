#pragma once
// Scores of one ranked retrieval list against a relevance label
// (`motionsim index evaluate`, docs/search.md "Retrieval benchmark").
//
// A query q of label l retrieves a ranked list; a clip of the list is
// relevant when its label is l (q itself is never in the list). With R the
// number of relevant clips in the whole library (q excluded, R >= 1) and the
// list cut to its first `cutoff` entries (cutoff = min(k, clips - 1): a list
// cannot be longer than the clips that are not the query):
//
//   precision@k = hits / cutoff
//   recall@k    = hits / R
//   AP@k        = (1 / min(R, cutoff)) sum_{i <= cutoff, rel_i} hits(i) / i
//
// hits the relevant clips among the first cutoff, hits(i) those among the
// first i. AP@k is the average precision over the top-k list only, normalised
// by the most relevant clips a list of that length can hold, so a list that
// starts with min(R, cutoff) relevant clips scores 1. MAP is its mean over
// queries.

#include <cstdint>
#include <span>

namespace motionsim {

struct RetrievalScores {
  int hits = 0;  // relevant clips among the first `cutoff`
  double precision = 0.0;
  double recall = 0.0;
  double average_precision = 0.0;
};

// `relevant[i]`: whether the list's entry of rank i + 1 is relevant (entries
// past `cutoff` are ignored; a list shorter than `cutoff` counts its missing
// entries as not relevant). Throws Error(kInvalidArgument) for cutoff < 1 or
// relevant_total < 1.
RetrievalScores retrieval_scores(std::span<const std::uint8_t> relevant, int relevant_total,
                                 int cutoff);

}  // namespace motionsim
