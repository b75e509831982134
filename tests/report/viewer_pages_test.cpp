// Choosing the report's viewer pages (on hand-made scores whose best, worst
// and most-disagreed pairs are known), and `evaluate --report` writing and
// linking them.

#include "motionsim/report/viewer_pages.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>

#include "support/test_data.h"

namespace motionsim::testing {
namespace {

MetricResult metric_with(const Metric& metric, double alignment_overlap, double similarity_overlap,
                         const PairSets& sets, const std::function<double(PairSet, int)>& score) {
  MetricResult m;
  m.metric = metric;
  m.comparisons[static_cast<int>(Comparison::kAlignment)].overlap.value = alignment_overlap;
  m.comparisons[static_cast<int>(Comparison::kSimilarity)].overlap.value = similarity_overlap;
  for (PairSet set : kAllPairSets) {
    for (std::size_t i = 0; i < sets.of(set).size(); ++i) {
      m.scores[static_cast<int>(set)].push_back(score(set, static_cast<int>(i)));
    }
  }
  return m;
}

EvaluationResult hand_made_result() {
  EvaluationResult result;
  result.sets = build_pair_sets(2);
  // Kendall-displacement: best for alignment (overlap 0.1), scores rising
  // with the member index. Angular distance: best for similarity (0.05),
  // distances rising with the index too, i.e. the reverse order of
  // similarity. Pearson-Euler: worst everywhere.
  result.metrics.push_back(metric_with(*Metric::parse("kendall-displacement"), 0.1, 0.3, result.sets,
                                       [](PairSet, int i) { return 0.01 * i; }));
  result.metrics.push_back(metric_with(Metric::distance(DistanceKind::kAngular), 0.2, 0.05, result.sets,
                                       [](PairSet, int i) { return 1.0 + i; }));
  result.metrics.push_back(metric_with(*Metric::parse("pearson-euler"), 0.4, 0.4, result.sets,
                                       [](PairSet, int i) { return -0.01 * i; }));
  return result;
}

TEST(ChooseViewerPairs, BestWorstAndDisagreePerSet) {
  const EvaluationResult result = hand_made_result();
  const std::vector<ViewerPageLink> links = choose_viewer_pairs(result);
  ASSERT_EQ(links.size(), 12u);  // three per set
  const int aligned_size = static_cast<int>(result.sets.of(PairSet::kAligned).size());  // 12
  // Aligned: best metric kendall-displacement; most similar = highest score
  // = last member, least = first. The other kind's best is angular, whose
  // ranks are the reverse: |r1 - r2| = |2 r1 - 1| is largest at the ends
  // (taken) and next at members 1 and n - 2; the first of those wins.
  EXPECT_EQ(links[0].set, PairSet::kAligned);
  EXPECT_EQ(links[0].kind, "best");
  EXPECT_EQ(links[0].member, aligned_size - 1);
  EXPECT_EQ(links[0].metric, "kendall-displacement");
  EXPECT_DOUBLE_EQ(links[0].score, 0.01 * (aligned_size - 1));
  EXPECT_EQ(links[1].kind, "worst");
  EXPECT_EQ(links[1].member, 0);
  EXPECT_EQ(links[2].kind, "disagree");
  EXPECT_EQ(links[2].member, 1);
  EXPECT_EQ(links[2].second_metric, "angular");
  EXPECT_DOUBLE_EQ(links[2].second_score, 2.0);
  EXPECT_EQ(links[2].file, "viewers/aligned-disagree.html");
  EXPECT_EQ(links[2].pair, result.sets.of(PairSet::kAligned)[1]);
  // Similar: best metric angular (a distance): most similar = smallest
  // distance = first member; the other kind's best for similarity is
  // kendall-displacement (0.3 < 0.4).
  const ViewerPageLink& similar_best = links[6];
  EXPECT_EQ(similar_best.set, PairSet::kSimilar);
  EXPECT_EQ(similar_best.kind, "best");
  EXPECT_EQ(similar_best.metric, "angular");
  EXPECT_EQ(similar_best.member, 0);
  EXPECT_EQ(links[7].member, static_cast<int>(result.sets.of(PairSet::kSimilar).size()) - 1);
  EXPECT_EQ(links[8].second_metric, "kendall-displacement");
  EXPECT_EQ(links[8].member, 1);
  // Distinct pages per set, with distinct file names overall.
  std::set<std::string> files;
  for (const ViewerPageLink& link : links) files.insert(link.file);
  EXPECT_EQ(files.size(), links.size());
}

TEST(ChooseViewerPairs, OnlyOneKindUsesTheSecondBest) {
  EvaluationResult result = hand_made_result();
  result.metrics.erase(result.metrics.begin() + 1);  // no distance left
  const std::vector<ViewerPageLink> links = choose_viewer_pairs(result);
  ASSERT_EQ(links.size(), 12u);
  EXPECT_EQ(links[2].second_metric, "pearson-euler");
}

TEST(ChooseViewerPairs, NoMetricsNoPages) {
  EvaluationResult result;
  result.sets = build_pair_sets(2);
  EXPECT_TRUE(choose_viewer_pairs(result).empty());
  EXPECT_EQ(viewer_pages_html(result, {}), "");
}

TEST(EvaluateReport, WritesAndLinksViewerPages) {
  TempDir dir;
  const CliResult synth = run_cli("synth --out '" + dir.file("takes") + "' --movements 2 --frames 40 --seed 3");
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  const std::string report = dir.file("report");
  const CliResult r = run_cli("evaluate '" + dir.file("takes") + "' --report '" + report + "' --bootstrap 0 --no-timing");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("viewer pages"), std::string::npos);
  const std::string html = read_text_file(std::filesystem::path(report) / "report.html");
  const std::regex link("href='(viewers/[a-z-]+\\.html)'");
  std::set<std::string> linked;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    linked.insert((*it)[1]);
  }
  EXPECT_EQ(linked.size(), 12u);  // three per pair set
  std::set<std::string> written;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(report) / "viewers")) {
    written.insert("viewers/" + entry.path().filename().string());
    const std::string page = read_text_file(entry.path());
    EXPECT_NE(page.find("\"format\":\"motionsim-viewer\""), std::string::npos) << entry.path();
  }
  EXPECT_EQ(written, linked);
}

}  // namespace
}  // namespace motionsim::testing
