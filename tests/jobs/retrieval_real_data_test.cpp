// The retrieval benchmark on real captures: a subset of the Bandai Namco
// Research Motion dataset (dataset-2, 30 fps, CC BY-NC 4.0,
// ../shared/data/bandai-namco), labelled by content from the file names as
// scripts/bandai_labels.py labels them. Skipped when the data is absent,
// failing under CI=true. The numbers of the whole subset are in
// docs/search.md; here, that a real library of another rig goes through with
// every ranking (the BVH takes carry authored Euler angles) and the counts
// and the stratified sample hold.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "motionsim/jobs/retrieval_job.h"
#include "motionsim/search/index_build.h"
#include "support/test_data.h"

namespace motionsim {
namespace {

namespace fs = std::filesystem;

TEST(RetrievalRealData, BandaiContentEveryRanking) {
  const fs::path dir =
      testing::source_dir().parent_path() / "shared" / "data" / "bandai-namco" / "dataset-2";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (testing::running_under_ci()) FAIL() << "CI=true but ../shared/data/bandai-namco is missing";
    GTEST_SKIP() << "../shared/data/bandai-namco/dataset-2 not found next to the project: skipped";
  }
  // Every sixth take: 130 of 779, every content class.
  const std::vector<std::string> files = collect_motion_files({dir.string()}, false);
  std::vector<std::string> taken;
  std::string manifest = "file,content\n";
  for (std::size_t f = 0; f < files.size(); f += 6) {
    taken.push_back(files[f]);
    // dataset-2_{content}_{style}_NNN.bvh
    const std::string name = fs::path(files[f]).filename().string();
    const std::size_t a = name.find('_');
    const std::size_t b = name.find('_', a + 1);
    manifest += name + "," + name.substr(a + 1, b - a - 1) + "\n";
  }
  testing::TempDir tmp;
  const IndexBuildReport report = build_index(taken, tmp.file("bandai.msidx"), IndexBuildOptions{});
  ASSERT_TRUE(report.skipped.empty()) << report.skipped.front().error;
  testing::write_text_file(tmp.file("labels.csv"), manifest);

  RetrievalRequest request;
  request.index = tmp.file("bandai.msidx");
  request.labels = tmp.file("labels.csv");
  request.label_column = "content";
  request.band = 0.1;
  request.queries = 20;
  request.bootstrap = 100;
  request.threads = 2;
  const RetrievalResult result = run_retrieval(request);
  EXPECT_EQ(result.clips, taken.size());
  EXPECT_EQ(result.labelled, taken.size());
  EXPECT_EQ(result.queries, 20u);
  EXPECT_EQ(result.classes, 10u);  // every class holds over 1/20 of the clips: a query each
  ASSERT_EQ(result.rankings.size(), 17u);
  EXPECT_TRUE(result.warnings.empty());
  for (const RankingRetrieval& ranking : result.rankings) {
    int queries = 0;
    for (const ClassRetrieval& c : ranking.classes) {
      queries += c.queries;
      EXPECT_GE(c.queries, 1) << c.label;
    }
    EXPECT_EQ(queries, 20) << ranking.name;
    for (const RetrievalValue* v : {&ranking.precision, &ranking.recall, &ranking.map}) {
      EXPECT_GE(v->value, 0.0) << ranking.name;
      EXPECT_LE(v->value, 1.0) << ranking.name;
      EXPECT_LE(v->ci.low, v->value + 1e-12) << ranking.name;
      EXPECT_GE(v->ci.high, v->value - 1e-12) << ranking.name;
    }
  }
}

}  // namespace
}  // namespace motionsim
