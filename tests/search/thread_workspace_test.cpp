// Each thread's search workspace outlives a query, but not its large buffers.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "motionsim/search/search.h"
#include "search/clip_engine.h"
#include "search_test_support.h"

namespace motionsim {
namespace {

std::vector<ClipView> views_of(const std::vector<ClipFeatures>& clips) {
  std::vector<ClipView> out;
  for (const ClipFeatures& c : clips) out.push_back(c.view());
  return out;
}

// With one thread the calling thread runs the search, so its workspace is the
// one the query used.
TEST(ThreadWorkspace, KeepsSmallBuffersAndReleasesLargeOnesAfterAQuery) {
  std::mt19937_64 rng(61);
  SearchOptions options;
  options.k = 2;
  options.threads = 1;
  options.prune = false;  // every candidate's cells filled

  const std::vector<ClipFeatures> small = {testing::random_clip(rng, 40, 2, "a"),
                                           testing::random_clip(rng, 44, 2, "b")};
  const ClipFeatures small_query = testing::random_clip(rng, 42, 2, "q");
  search_library(small_query.view(), views_of(small), options);
  const std::size_t kept = detail::clip_mode::thread_workspace().cells.capacity();
  EXPECT_GE(kept, 40u * 42u / 2);  // a band of cells, kept for the next query

  // 1,500 x 1,500 frames without a band: 2.25 M cells, 18 MB, over the 16 MB kept.
  const std::vector<ClipFeatures> large = {testing::random_clip(rng, 1500, 2, "long")};
  const ClipFeatures large_query = testing::random_clip(rng, 1500, 2, "q");
  const SearchResult result = search_library(large_query.view(), views_of(large), options);
  ASSERT_EQ(result.matches.size(), 1u);
  EXPECT_EQ(detail::clip_mode::thread_workspace().cells.capacity(), 0u);

  // And the next small query is answered as before.
  const SearchResult again = search_library(small_query.view(), views_of(small), options);
  options.prune = true;
  const SearchResult pruned = search_library(small_query.view(), views_of(small), options);
  ASSERT_EQ(again.matches.size(), pruned.matches.size());
  for (std::size_t r = 0; r < again.matches.size(); ++r) {
    EXPECT_EQ(again.matches[r].clip, pruned.matches[r].clip);
    EXPECT_EQ(again.matches[r].distance, pruned.matches[r].distance);
  }
}

}  // namespace
}  // namespace motionsim
