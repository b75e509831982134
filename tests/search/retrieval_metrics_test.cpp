// precision@k, recall@k and AP@k against values worked out by hand.

#include "motionsim/search/retrieval_metrics.h"

#include <gtest/gtest.h>

#include <vector>

#include "motionsim/core/error.h"

namespace motionsim {
namespace {

RetrievalScores scores(std::vector<std::uint8_t> relevant, int total, int cutoff) {
  return retrieval_scores(relevant, total, cutoff);
}

TEST(RetrievalMetrics, MixedList) {
  // Relevant at ranks 1 and 3 of 5, three relevant clips in the library:
  // AP = (1/1 + 2/3) / min(3, 5).
  const RetrievalScores s = scores({1, 0, 1, 0, 0}, 3, 5);
  EXPECT_EQ(s.hits, 2);
  EXPECT_DOUBLE_EQ(s.precision, 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.average_precision, (1.0 + 2.0 / 3.0) / 3.0);
}

TEST(RetrievalMetrics, EveryRelevantClipFoundLate) {
  // Ranks 2 and 3 of 3, two relevant: AP = (1/2 + 2/3) / 2.
  const RetrievalScores s = scores({0, 1, 1}, 2, 3);
  EXPECT_DOUBLE_EQ(s.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.average_precision, (0.5 + 2.0 / 3.0) / 2.0);
}

TEST(RetrievalMetrics, PerfectListsScoreOne) {
  // Fewer relevant clips than the cutoff, all first.
  EXPECT_DOUBLE_EQ(scores({1, 1, 0, 0}, 2, 4).average_precision, 1.0);
  // More relevant clips than the cutoff: the normaliser is the cutoff.
  const RetrievalScores s = scores({1, 1, 1}, 10, 3);
  EXPECT_DOUBLE_EQ(s.average_precision, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall, 0.3);
}

TEST(RetrievalMetrics, ShortListsCountMissingEntriesAsNotRelevant) {
  // One entry of a top-10 list (the band skipped the others).
  const RetrievalScores s = scores({1}, 5, 10);
  EXPECT_DOUBLE_EQ(s.precision, 0.1);
  EXPECT_DOUBLE_EQ(s.recall, 0.2);
  EXPECT_DOUBLE_EQ(s.average_precision, 1.0 / 5.0);
  const RetrievalScores none = scores({}, 1, 10);
  EXPECT_EQ(none.hits, 0);
  EXPECT_DOUBLE_EQ(none.average_precision, 0.0);
}

TEST(RetrievalMetrics, EntriesPastTheCutoffAreIgnored) {
  const RetrievalScores s = scores({0, 0, 1, 1}, 2, 2);
  EXPECT_EQ(s.hits, 0);
  EXPECT_DOUBLE_EQ(s.precision, 0.0);
  EXPECT_DOUBLE_EQ(s.average_precision, 0.0);
}

TEST(RetrievalMetrics, RefusesEmptyCutoffAndQueriesWithoutRelevantClips) {
  EXPECT_THROW(scores({1}, 1, 0), Error);
  EXPECT_THROW(scores({1}, 0, 1), Error);
}

}  // namespace
}  // namespace motionsim
