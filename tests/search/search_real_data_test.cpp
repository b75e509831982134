// Pruned search equals the brute force on a real library (issue 22): the
// Bandai Namco Research Motion dataset subset (dataset-2, 30 fps, CC BY-NC
// 4.0, ../shared/data/bandai-namco), indexed and searched through the index
// as the CLI does (SearchLibrary over the open index: stored summaries,
// clip data verified on first read), every content class as queries, each
// excluding itself, angular and position, with and without a band, and the
// two-stage rerank. Real captures are where the bounds are loose and the
// candidates many: the case the generated libraries of search_test.cpp do
// not reach.
//
// No joint map: the resolver reads the Bandai rig's names.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "motionsim/search/index_build.h"
#include "motionsim/search/motion_index.h"
#include "motionsim/search/search.h"
#include "motionsim/search/search_library.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

fs::path bandai_dir() {
  const fs::path dir =
      testing::source_dir().parent_path() / "shared" / "data" / "bandai-namco" / "dataset-2";
  std::error_code ec;
  return fs::is_directory(dir, ec) ? dir : fs::path();
}

// `dataset-2_{content}_{style}_NNN`: the content.
std::string content_of(std::string_view name) {
  const std::size_t a = name.find('_');
  const std::size_t b = name.find('_', a + 1);
  return std::string(name.substr(a + 1, b - a - 1));
}

void expect_same(const SearchResult& pruned, const SearchResult& brute, const std::string& what) {
  ASSERT_EQ(pruned.matches.size(), brute.matches.size()) << what;
  for (std::size_t r = 0; r < brute.matches.size(); ++r) {
    EXPECT_EQ(pruned.matches[r].clip, brute.matches[r].clip) << what << " rank " << r;
    EXPECT_EQ(pruned.matches[r].distance, brute.matches[r].distance) << what << " rank " << r;
    ASSERT_EQ(pruned.matches[r].score.has_value(), brute.matches[r].score.has_value()) << what;
    if (brute.matches[r].score) {
      EXPECT_EQ(*pruned.matches[r].score, *brute.matches[r].score) << what << " rank " << r;
    }
  }
}

TEST(SearchRealData, BandaiPrunedEqualsBruteForceForEveryClass) {
  const fs::path dir = bandai_dir();
  if (dir.empty()) {
    if (testing::running_under_ci()) FAIL() << "CI=true but ../shared/data/bandai-namco is missing";
    GTEST_SKIP() << "../shared/data/bandai-namco/dataset-2 not found next to the project: skipped";
  }
  // Every third take (260 of 779: every class and style, a real library's
  // near neighbours), indexed as `motionsim index build` does.
  std::vector<std::string> files = collect_motion_files({dir.string()}, false);
  std::vector<std::string> taken;
  for (std::size_t f = 0; f < files.size(); f += 3) taken.push_back(files[f]);
  testing::TempDir tmp;
  IndexBuildOptions build;
  const IndexBuildReport report = build_index(taken, tmp.file("bandai.msidx"), build);
  ASSERT_TRUE(report.skipped.empty()) << report.skipped.front().error;
  const MotionIndex index = MotionIndex::open(tmp.file("bandai.msidx"));
  const SearchLibrary library(index);
  ASSERT_EQ(library.size(), taken.size());

  // Two queries per content class.
  std::map<std::string, std::vector<int>> classes;
  for (std::size_t c = 0; c < library.size(); ++c)
    classes[content_of(library.clip(c).name)].push_back(static_cast<int>(c));
  ASSERT_EQ(classes.size(), 10u);
  std::vector<int> queries;
  for (const auto& [name, members] : classes) {
    queries.push_back(members[members.size() / 3]);
    queries.push_back(members[2 * members.size() / 3]);
  }

  struct Case {
    DtwCost by;
    std::optional<double> band;
    std::optional<Metric> rerank;
  };
  const std::vector<Case> cases = {{DtwCost::kAngular, 0.1, std::nullopt},
                                   {DtwCost::kPosition, 0.1, std::nullopt},
                                   {DtwCost::kAngular, std::nullopt, std::nullopt},
                                   {DtwCost::kAngular, 0.1, Metric::parse("kendall-displacement")}};
  std::int64_t computed = 0;
  std::int64_t candidates = 0;
  for (const Case& test : cases) {
    for (std::size_t q = 0; q < queries.size(); ++q) {
      // Without a band or with a rerank, a query per class is enough.
      if ((!test.band || test.rerank) && q % 2 == 1) continue;
      SearchOptions options;
      options.k = 10;
      options.by = test.by;
      options.band = test.band;
      options.rerank = test.rerank;
      options.threads = 2;
      options.exclude = {queries[q]};
      const ClipView& query = library.features(queries[q]);
      const SearchResult pruned = search_library(query, library, options);
      options.prune = false;
      const SearchResult brute = search_library(query, library, options);
      expect_same(pruned, brute,
                  std::string(query.name) + " by " + std::string(dtw_cost_name(test.by)) +
                      (test.band ? " band" : "") + (test.rerank ? " rerank" : ""));
      computed += pruned.stats.dtw_computed;
      candidates += pruned.stats.candidates;
    }
  }
  // And the pruning does prune on it (a loose guard, not a benchmark).
  EXPECT_LT(computed * 3, candidates);
}

}  // namespace
}  // namespace motionsim
