// Sharded search (search_library_shard + merge_search_shards) against
// search_library itself, the index build steps against build_index, and
// index_pair_scores against clip_distance and rerank_score.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "motionsim/core/error.h"
#include "motionsim/search/index_build.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/search/search.h"
#include "motionsim/search/search_summaries.h"
#include "motionsim/synth/synthetic_dataset.h"
#include "search_test_support.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

using testing::random_clip;
using testing::views;

void expect_same_matches(const SearchResult& got, const SearchResult& expected,
                         const std::string& what) {
  ASSERT_EQ(got.matches.size(), expected.matches.size()) << what;
  for (std::size_t i = 0; i < got.matches.size(); ++i) {
    const SearchMatch& a = got.matches[i];
    const SearchMatch& b = expected.matches[i];
    EXPECT_EQ(a.clip, b.clip) << what << " rank " << i;
    EXPECT_EQ(a.start_frame, b.start_frame) << what << " rank " << i;
    EXPECT_EQ(a.end_frame, b.end_frame) << what << " rank " << i;
    EXPECT_EQ(a.distance, b.distance) << what << " rank " << i;  // bit for bit
    EXPECT_EQ(a.score.has_value(), b.score.has_value()) << what << " rank " << i;
    if (a.score && b.score && !std::isnan(*b.score)) {
      EXPECT_EQ(*a.score, *b.score) << what << " rank " << i;
    }
  }
}

// Splits [0, n) at the given cut points, searches each shard (in reverse
// order, as a cluster may deliver them) and merges.
SearchResult sharded(const ClipView& query, std::span<const ClipView> library,
                     const SearchOptions& options, std::vector<std::size_t> cuts) {
  cuts.insert(cuts.begin(), 0);
  cuts.push_back(library.size());
  std::vector<SearchResult> shards;
  for (std::size_t s = cuts.size() - 1; s > 0; --s) {
    shards.push_back(
        search_library_shard(query, SearchLibrary(library), cuts[s - 1], cuts[s], options));
  }
  return merge_search_shards(shards, options);
}

TEST(SearchShards, ClipModeMergesToTheWholeLibrarysTopK) {
  const testing::SynthLibrary lib = testing::synth_library(5, 4, 60);
  const std::vector<ClipView> library = views(lib.features);
  const ClipView query = library[6];
  const std::vector<std::vector<std::size_t>> splits = {{}, {10}, {1, 2, 3}, {7, 8, 15}, {19}};
  for (int k : {1, 3, 25}) {
    for (std::optional<double> band : {std::optional<double>(), std::optional<double>(0.1)}) {
      SearchOptions options;
      options.k = k;
      options.band = band;
      options.exclude = {6};
      const SearchResult whole = search_library(query, library, options);
      for (const auto& cuts : splits) {
        const SearchResult merged = sharded(query, library, options, cuts);
        expect_same_matches(
            merged, whole, "k " + std::to_string(k) + " shards " + std::to_string(cuts.size() + 1));
        EXPECT_EQ(merged.stats.candidates, whole.stats.candidates);
        EXPECT_EQ(merged.stats.skipped, whole.stats.skipped);
        ASSERT_EQ(merged.stats.pruned.size(), whole.stats.pruned.size());
        for (std::size_t b = 0; b < merged.stats.pruned.size(); ++b) {
          EXPECT_EQ(merged.stats.pruned[b].bound, whole.stats.pruned[b].bound);
        }
      }
    }
  }
}

TEST(SearchShards, RerankMergesTheShortlistThenOrdersByScore) {
  const testing::SynthLibrary lib = testing::synth_library(4, 5, 60);
  const std::vector<ClipView> library = views(lib.features);
  const ClipView query = library[3];
  for (int shortlist : {0, 4, 30}) {
    SearchOptions options;
    options.k = 3;
    options.rerank = Metric::parse("kendall-displacement");
    options.shortlist = shortlist;
    const SearchResult whole = search_library(query, library, options);
    ASSERT_EQ(whole.matches.size(), 3u);
    for (const auto& cuts : std::vector<std::vector<std::size_t>>{{}, {5}, {2, 9, 11, 17}}) {
      expect_same_matches(
          sharded(query, library, options, cuts), whole,
          "shortlist " + std::to_string(shortlist) + " shards " + std::to_string(cuts.size() + 1));
    }
    // A shard alone: its shortlist, all scored, in distance order.
    const SearchResult shard = search_library_shard(query, SearchLibrary(library), 0, 10, options);
    for (std::size_t i = 0; i < shard.matches.size(); ++i) {
      EXPECT_TRUE(shard.matches[i].score.has_value());
      if (i > 0) {
        EXPECT_LE(shard.matches[i - 1].distance, shard.matches[i].distance);
      }
    }
  }
}

TEST(SearchShards, SubsequenceMergesKeptMatchesAcrossShards) {
  std::mt19937_64 rng(3);
  std::vector<ClipFeatures> clips;
  for (int c = 0; c < 9; ++c)
    clips.push_back(random_clip(rng, c == 4 ? 8 : 40 + 9 * c, 3, "r" + std::to_string(c)));
  const std::vector<ClipView> library = views(clips);
  const ClipFeatures query = random_clip(rng, 12, 3, "q");
  for (int k : {1, 4, 12}) {
    SearchOptions options;
    options.mode = SearchMode::kSubsequence;
    options.k = k;
    const SearchResult whole = search_library(query.view(), library, options);
    ASSERT_FALSE(whole.matches.empty());
    // Shard {4} holds only the 8-frame clip, shorter than the query.
    for (const auto& cuts : std::vector<std::vector<std::size_t>>{{}, {3}, {4, 5}, {1, 2, 6, 8}}) {
      const SearchResult merged = sharded(query.view(), library, options, cuts);
      expect_same_matches(merged, whole,
                          "k " + std::to_string(k) + " shards " + std::to_string(cuts.size() + 1));
      EXPECT_EQ(merged.stats.candidates, whole.stats.candidates);
    }
  }
  // The whole library's refusal, from any shard.
  const ClipFeatures longest = random_clip(rng, 200, 3, "long");
  SearchOptions options;
  options.mode = SearchMode::kSubsequence;
  try {
    search_library_shard(longest.view(), SearchLibrary(library), 0, 1, options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIncompatible);
    EXPECT_NE(std::string(e.what()).find("longer than every library clip"), std::string::npos);
  }
  EXPECT_THROW(search_library_shard(query.view(), SearchLibrary(library), 5, 10, options), Error);
  EXPECT_THROW(search_library_shard(query.view(), SearchLibrary(library), 6, 5, options), Error);
}

TEST(SearchShards, IndexPairScoresAreClipDistanceAndRerankScore) {
  const testing::SynthLibrary lib = testing::synth_library(2, 2, 50);
  const std::vector<ClipView> clips = views(lib.features);
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 0}, {2, 3}, {3, 3}};
  const std::vector<double> angular =
      index_pair_scores(clips, pairs, *Metric::parse("angular"), 0.2);
  const std::vector<double> position = index_pair_scores(clips, pairs, *Metric::parse("position"));
  const Metric kendall = *Metric::parse("kendall-quaternion");
  const std::vector<double> correlation = index_pair_scores(clips, pairs, kendall, 0.2);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const ClipView& a = clips[pairs[p].first];
    const ClipView& b = clips[pairs[p].second];
    EXPECT_EQ(angular[p], clip_distance(a, b, DtwCost::kAngular, 0.2)) << p;
    EXPECT_EQ(position[p], clip_distance(a, b, DtwCost::kPosition)) << p;
    EXPECT_EQ(correlation[p], rerank_score(a, b, kendall, DtwCost::kAngular, 0.2)) << p;
  }
  EXPECT_EQ(angular[3], 0.0);  // a clip against itself
  EXPECT_THROW(index_pair_scores(clips, pairs, *Metric::parse("velocity")), Error);
  const std::vector<std::pair<int, int>> out_of_range = {{0, 4}};
  EXPECT_THROW(index_pair_scores(clips, out_of_range, *Metric::parse("angular")), Error);
}

TEST(IndexBuildSteps, StepsWriteTheIndexBuildIndexWrites) {
  testing::TempDir dir;
  SynthOptions synth;
  synth.movements = 2;
  synth.takes = 3;
  synth.frames = 40;
  write_synthetic_dataset(synth, (dir.path() / "takes").string());
  testing::write_text_file(dir.path() / "takes" / "zz_broken.bvh", "HIERARCHY\nROOT Hips\n{\n");
  IndexBuildOptions options;
  const IndexBuildReport whole =
      build_index({(dir.path() / "takes").string()}, dir.file("whole.msidx"), options);

  const std::vector<std::string> files = collect_motion_files({(dir.path() / "takes").string()});
  std::vector<IndexedFile> indexed;
  for (auto it = files.rbegin(); it != files.rend(); ++it)
    indexed.push_back(index_file(*it, options.joints, {}));
  std::reverse(indexed.begin(), indexed.end());
  IndexWriter writer(dir.file("steps.msidx"), index_metadata(options));
  IndexBuildReport report;
  for (IndexedFile& file : indexed) add_indexed_file(writer, file, report);
  writer.commit();
  EXPECT_EQ(report.clips_added, whole.clips_added);
  ASSERT_EQ(report.skipped.size(), 1u);
  EXPECT_EQ(report.skipped[0].path, whole.skipped[0].path);
  EXPECT_EQ(report.skipped[0].error, whole.skipped[0].error);

  const MotionIndex a = MotionIndex::open(dir.file("whole.msidx"));
  const MotionIndex b = MotionIndex::open(dir.file("steps.msidx"));
  ASSERT_EQ(a.clip_count(), b.clip_count());
  ASSERT_EQ(a.arrays().size(), b.arrays().size());
  for (std::size_t c = 0; c < a.clip_count(); ++c) {
    const ClipView x = a.clip(c), y = b.clip(c);
    EXPECT_EQ(x.source_path, y.source_path);
    EXPECT_TRUE(
        std::equal(x.rotations.begin(), x.rotations.end(), y.rotations.begin(), y.rotations.end()));
    EXPECT_TRUE(
        std::equal(x.positions.begin(), x.positions.end(), y.positions.begin(), y.positions.end()));
    for (const IndexArrayInfo& info : a.arrays()) {
      const auto u = a.clip_array(c, info.name), v = b.clip_array(c, info.name);
      EXPECT_TRUE(std::equal(u.begin(), u.end(), v.begin(), v.end())) << info.name;
    }
  }
}

}  // namespace
}  // namespace motionsim
